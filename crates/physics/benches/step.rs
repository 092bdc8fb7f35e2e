//! Real-time factor of the three-box loop scene (a 6.98 m rope around three boxes, two
//! pullers at 0.2 m/s with a 40 N limit) at 55, 110 and 220 segments. One iteration is one
//! simulated second (60 steps); RTF = 1 s / time per iteration, printed after each group.

use criterion::{criterion_group, criterion_main, Criterion};
use physics::scenes;
use std::time::Instant;

fn bench_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("three_boxes_loop_1s");
    group.sample_size(10);
    for segments in [55usize, 110, 220] {
        // Settle 1 s first so the rope is taut around the boxes.
        let mut world = scenes::three_boxes_loop(segments, 0.2, 40.0);
        world.step_n(60).expect("scene is stable");
        group.bench_function(format!("{segments}_segments"), |b| {
            b.iter(|| {
                // Restart from the settled state whenever the pullers have gone far.
                if world.time() > 20.0 {
                    world = scenes::three_boxes_loop(segments, 0.2, 40.0);
                    world.step_n(60).expect("scene is stable");
                }
                world.step_n(60).expect("scene is stable");
            })
        });
        // A plain measurement for the report.
        let mut w = scenes::three_boxes_loop(segments, 0.2, 40.0);
        let t0 = Instant::now();
        w.step_n(600).expect("scene is stable");
        let rtf = 10.0 / t0.elapsed().as_secs_f64();
        println!("RTF {segments} segments: {rtf:.1}");
    }
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
