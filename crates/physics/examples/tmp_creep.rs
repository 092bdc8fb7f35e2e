use physics::*;
// One 5 kg box (μs 0.5, μk 0.4), a rope in a U round its far side, both ends pulled by
// force pullers with total F; expected: rest below μs·m·g, else a = (F − μk·m·g)/m.
fn main() {
    let ratio: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1.2);
    let segs: usize = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(110);
    let g = STANDARD_GRAVITY;
    let (m, ms, mk) = (5.0, 0.5, 0.4);
    let f = ratio * ms * m * g;
    let mut b = WorldBuilder::new();
    let bx =
        b.add_body(BodyDef::rectangle(0.5, 0.5, m, DVec2::ZERO, 0.0).with_floor_friction(ms, mk));
    let p0 = b.add_puller(PullerDef::new(
        DVec2::new(-0.2, 1.5),
        Drive::Force(DVec2::new(0.0, f / 2.0)),
    ));
    let p1 = b.add_puller(PullerDef::new(
        DVec2::new(0.2, 1.5),
        Drive::Force(DVec2::new(0.0, f / 2.0)),
    ));
    let path = vec![
        DVec2::new(-0.2, 1.5),
        DVec2::new(-0.26, -0.26),
        DVec2::new(0.26, -0.26),
        DVec2::new(0.2, 1.5),
    ];
    let mut rope = RopeDef::new(path, segs).with_ends(RopeEnd::Puller(p0), RopeEnd::Puller(p1));
    rope.length = None;
    rope.floor_friction = std::env::var("RF")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.3);
    rope.body_friction = std::env::var("BF")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.3);
    b.add_rope(rope);
    let mut w = b.build().unwrap();
    let mut v_prev = 0.0;
    let mut t_prev = 0.0;
    for s in 0..600 {
        w.step().unwrap();
        if s % 60 == 59 {
            let st = w.state();
            let v = st.body_velocity[bx].y;
            let a = (v - v_prev) / (w.time() - t_prev);
            println!(
                "t {:4.1} y {:.4} v {:.4} a {:.3} (expected {:.3}) T0 {:.2} T1 {:.2}",
                w.time(),
                st.body_position[bx].y,
                v,
                a,
                if ratio < 1.0 {
                    0.0
                } else {
                    (f - mk * m * g) / m
                },
                st.rope_start_force[0].length(),
                st.rope_end_force[0].length()
            );
            v_prev = v;
            t_prev = w.time();
        }
    }
}
