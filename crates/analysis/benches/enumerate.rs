//! Arrangements per second of Analyze-Config for three boxes (the two settings), and
//! the cost of one incremental hull evaluation against a full hull.
//!
//! `cargo bench -p analysis --bench enumerate`. Criterion reports time per enumeration; the
//! throughput line is in arrangements (elements) per second.

use analysis::boxes::parse_boxes;
use analysis::enumerate::bridge_hull::BridgeHull;
use analysis::enumerate::{enumerate, Options, Spec};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use geom::{ConvexPolygon, DVec2, Pose};

fn enumeration(c: &mut Criterion) {
    let boxes = parse_boxes("1.0x0.5,0.8x0.4,0.6x0.6").unwrap();
    let mut group = c.benchmark_group("enumerate_three_boxes");
    group.sample_size(10);
    for (dtheta, res) in [(15.0, 0.1), (5.0, 0.02)] {
        let spec = Spec::new(boxes.clone(), f64::to_radians(dtheta), res).unwrap();
        let count = enumerate(&spec, Options::default()).unwrap().arrangements;
        group.throughput(Throughput::Elements(count));
        group.bench_function(format!("{dtheta}deg_{res}m"), |b| {
            b.iter(|| enumerate(black_box(&spec), Options::default()).unwrap())
        });
    }
    group.finish();
}

fn hull_step(c: &mut Criterion) {
    let h = ConvexPolygon::rectangle(1.8, 0.9).unwrap();
    let k = ConvexPolygon::rectangle(0.6, 0.3)
        .unwrap()
        .transformed(&Pose::new(0.0, 0.0, 0.4));
    let path: Vec<DVec2> = (0..1000)
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / 1000.0;
            DVec2::new(1.4 * t.cos(), 0.9 * t.sin())
        })
        .collect();
    let mut group = c.benchmark_group("hull_of_two_polygons");
    group.throughput(Throughput::Elements(path.len() as u64));
    group.bench_function("incremental_bridges", |b| {
        let mut bh = BridgeHull::default();
        bh.set_fixed(h.vertices());
        bh.set_moving(k.vertices());
        b.iter(|| path.iter().map(|&c| bh.perimeter(c)).sum::<f64>())
    });
    group.bench_function("full_hull", |b| {
        let mut pts = Vec::with_capacity(8);
        b.iter(|| {
            path.iter()
                .map(|&c| {
                    pts.clear();
                    pts.extend_from_slice(h.vertices());
                    pts.extend(k.vertices().iter().map(|&v| v + c));
                    geom::hull_perimeter(&pts)
                })
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, enumeration, hull_step);
criterion_main!(benches);
