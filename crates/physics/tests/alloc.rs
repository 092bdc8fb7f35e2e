//! A step does not allocate: a counting global allocator around 100 steps of scenes that
//! exercise every stage (rope on boxes, polygon–polygon contacts through EPA, disks).

use physics::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Whether this thread's allocations are counted: only the stepping thread's, so that
    /// the test harness's own threads (its output, its timers) do not count.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by this thread while `w` takes `n` steps (a step runs on the calling
/// thread only).
fn count_steps(w: &mut World, n: usize) -> usize {
    let before = ALLOCS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    let stepped = w.step_n(n);
    COUNTING.with(|c| c.set(false));
    let after = ALLOCS.load(Ordering::Relaxed);
    stepped.unwrap();
    after - before
}

#[test]
fn steps_do_not_allocate() {
    let mut w = scenes::three_boxes_loop(110, 0.2, 40.0);
    assert_eq!(count_steps(&mut w, 100), 0, "three-box loop");

    let hex = |x: f64| {
        let pts: Vec<DVec2> = (0..6)
            .map(|k| {
                DVec2::from_angle(k as f64 * std::f64::consts::TAU / 6.0) * 0.3 + DVec2::new(x, 0.0)
            })
            .collect();
        BodyDef::new(
            Shape::Polygon(geom::ConvexPolygon::new(pts).unwrap()),
            MassSpec::Density(20.0),
            DVec2::new(x, 0.0),
            0.1,
        )
    };
    let mut b = WorldBuilder::new();
    b.add_body(hex(0.0).with_velocity(DVec2::new(1.0, 0.0), 0.5));
    b.add_body(hex(0.55));
    b.add_body(BodyDef::rectangle(0.4, 0.4, 5.0, DVec2::new(1.2, 0.0), 0.3));
    b.add_body(
        BodyDef::disk(0.17, 30.0, DVec2::new(-0.7, 0.0)).with_velocity(DVec2::new(2.0, 0.0), 0.0),
    );
    let mut w = b.build().unwrap();
    assert_eq!(count_steps(&mut w, 100), 0, "polygons and disks");
}
