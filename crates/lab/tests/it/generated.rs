//! Generated scenes: deterministic for a seed, and every scene of seeds 1..=200 parses,
//! validates and has what `docs/generated-scenes.md` says it has.

use geom::polygon::convex_gap;
use geom::DVec2;
use lab::scenario::generate::ROPE_BEYOND_HULL_M;
use lab::scenario::{generate, load, GenerateParams};

fn corners(b: &lab::scenario::BoxSection) -> [DVec2; 4] {
    analysis::boxes::BoxDims::new(b.size[0], b.size[1])
        .unwrap()
        .corners(&geom::Pose::new(
            b.pose[0],
            b.pose[1],
            b.pose[2].to_radians(),
        ))
}

#[test]
fn a_seed_gives_the_same_scene_and_another_seed_another() {
    let p = GenerateParams {
        seed: 7,
        ..GenerateParams::default()
    };
    let a = generate(&p).unwrap();
    let b = generate(&p).unwrap();
    assert_eq!(a.text, b.text);
    assert_eq!(a.summary, b.summary);
    let c = generate(&GenerateParams {
        seed: 8,
        ..p.clone()
    })
    .unwrap();
    assert_ne!(a.text, c.text);
    assert_ne!(a.summary.hash, c.summary.hash);
}

#[test]
fn every_scene_of_seeds_1_to_200_validates_and_follows_the_distribution() {
    let mut counts = [0usize; 6];
    for seed in 1..=200 {
        let p = GenerateParams {
            seed,
            ..GenerateParams::default()
        };
        let g = generate(&p).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        // The text parses and validates on its own (no overlaps: validate refuses them).
        let sc = load(&g.text, &[]).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let f = &sc.file;
        let n = f.boxes.len();
        assert!((2..=5).contains(&n), "seed {seed}: {n} boxes");
        counts[n] += 1;
        assert_eq!(f.plan, ["bind", "ratchet:3", "floss:2"]);
        for b in &f.boxes {
            for s in b.size {
                assert!((0.2..=0.6).contains(&s), "seed {seed}: side {s}");
            }
            assert!(
                (1.5..=6.0).contains(&b.mass),
                "seed {seed}: mass {}",
                b.mass
            );
        }
        // Headings within 25° of each other.
        let h: Vec<f64> = f.boxes.iter().map(|b| b.pose[2]).collect();
        let spread =
            h.iter().cloned().fold(f64::MIN, f64::max) - h.iter().cloned().fold(f64::MAX, f64::min);
        assert!(
            spread <= 25.0 + 1e-9,
            "seed {seed}: headings spread {spread}°"
        );
        // Every box within 0.1 m of another, none overlapping, the group connected.
        let c: Vec<[DVec2; 4]> = f.boxes.iter().map(corners).collect();
        let near = |i: usize, j: usize| convex_gap(&c[i], &c[j]) <= 0.1 + 1e-6;
        let mut reached = vec![false; n];
        let mut stack = vec![0];
        reached[0] = true;
        while let Some(i) = stack.pop() {
            for (j, r) in reached.iter_mut().enumerate() {
                if !*r && near(i, j) {
                    *r = true;
                    stack.push(j);
                }
            }
        }
        assert!(
            reached.iter().all(|&r| r),
            "seed {seed}: group not connected"
        );
        for i in 0..n {
            for j in i + 1..n {
                assert!(convex_gap(&c[i], &c[j]) >= -1e-9, "seed {seed}: overlap");
            }
        }
        for (k, gap) in g.summary.gaps_m.iter().enumerate() {
            assert!((0.0..=0.1).contains(gap), "seed {seed}: gap {k} {gap}");
        }
        // The rope: hull + 2.7 m, its laid path clear of every box, the robots too.
        let rope = f.rope.as_ref().unwrap();
        let want = sc.start_perimeter() + ROPE_BEYOND_HULL_M;
        assert!(
            (rope.length.unwrap() - want).abs() < 1e-9,
            "seed {seed}: rope"
        );
        for w in rope.path.windows(2) {
            let seg = [DVec2::from(w[0]), DVec2::from(w[1])];
            for (k, box_corners) in c.iter().enumerate() {
                let d = convex_gap(&seg, box_corners);
                assert!(
                    d > 0.1,
                    "seed {seed}: the rope passes {d} m from box {}",
                    k + 1
                );
            }
        }
        for r in &f.robots {
            let centre = DVec2::new(r.pose[0], r.pose[1]);
            for box_corners in &c {
                let d = convex_gap(&[centre], box_corners);
                assert!(d > 0.5, "seed {seed}: {} is {d} m from a box", r.name);
            }
        }
    }
    // Every count drawn, none rare (uniform on 2..=5: 50 each expected).
    for (n, &count) in counts.iter().enumerate().skip(2) {
        assert!(count >= 30, "{n} boxes in {count} of 200 seeds");
    }
}

#[test]
fn out_of_range_parameters_are_refused_by_name() {
    let bad = |p: GenerateParams| generate(&p).unwrap_err().field;
    let d = GenerateParams::default;
    assert_eq!(
        bad(GenerateParams {
            boxes: (0, 3),
            ..d()
        }),
        "boxes"
    );
    assert_eq!(
        bad(GenerateParams {
            side_m: (0.6, 0.2),
            ..d()
        }),
        "side-m"
    );
    assert_eq!(
        bad(GenerateParams {
            mass_kg: (f64::NAN, 2.0),
            ..d()
        }),
        "mass-kg"
    );
    assert_eq!(
        bad(GenerateParams {
            spread_deg: 120.0,
            ..d()
        }),
        "spread-deg"
    );
    assert_eq!(
        bad(GenerateParams {
            plan: vec!["dance".into()],
            ..d()
        }),
        "plan"
    );
}
