//! Mass properties of shapes and the floor support points that carry a body's weight.
//!
//! A body on the floor presses with its weight m·g spread over its footprint. The solver
//! replaces that pressure by a few *support points*, each with a share of the load, chosen so
//! that (1) the loads sum to m·g, (2) their centre of pressure is the centre of mass, and
//! (3) the friction torque of a body spinning in place about its centre, Σ μ·Nᵢ·|rᵢ|, equals
//! that of uniform pressure, μ·(m·g/A)·∫|r| dA. Sliding and turning then couple through the
//! points as they do on a real floor (the limit surface), instead of being capped separately.

use crate::model::Shape;
use crate::DVec2;

/// Mass (kg) and moment of inertia about the centroid (kg·m²) of `shape` with total `mass`.
pub fn inertia(shape: &Shape, mass: f64) -> f64 {
    match shape {
        Shape::Rectangle { length, width } => mass * (length * length + width * width) / 12.0,
        Shape::Disk { radius } => 0.5 * mass * radius * radius,
        Shape::Polygon(p) => {
            let v = p.vertices();
            let n = v.len();
            let c = p.centroid();
            let (mut num, mut area2) = (0.0, 0.0);
            for i in 0..n {
                let (a, b) = (v[i] - c, v[(i + 1) % n] - c);
                let cr = geom::cross(a, b);
                num += cr * (a.dot(a) + a.dot(b) + b.dot(b));
                area2 += cr;
            }
            // ∫|r|² dA = Σ cr·(a·a + a·b + b·b)/12, area = Σ cr / 2.
            mass * (num / 12.0) / (0.5 * area2)
        }
    }
}

/// The outline of a polygonal shape centred on its centroid (rectangles included), or
/// `None` for a disk.
pub fn centred_vertices(shape: &Shape) -> Option<Vec<DVec2>> {
    match shape {
        Shape::Rectangle { length, width } => {
            let (hl, hw) = (0.5 * length, 0.5 * width);
            Some(vec![
                DVec2::new(-hl, -hw),
                DVec2::new(hl, -hw),
                DVec2::new(hl, hw),
                DVec2::new(-hl, hw),
            ])
        }
        Shape::Disk { .. } => None,
        Shape::Polygon(p) => {
            let c = p.centroid();
            Some(p.vertices().iter().map(|&v| v - c).collect())
        }
    }
}

/// Radius of the smallest origin-centred disk that holds the (centred) shape, m.
pub fn bounding_radius(shape: &Shape) -> f64 {
    match centred_vertices(shape) {
        Some(v) => v.iter().fold(0.0f64, |m, p| m.max(p.length())),
        None => match shape {
            Shape::Disk { radius } => *radius,
            _ => unreachable!("only disks have no vertices"),
        },
    }
}

/// ∫|r| dA over a polygon centred on the origin, m³ (midpoint rule on a fine triangulation).
fn polar_first_moment(vertices: &[DVec2]) -> f64 {
    const SUB: usize = 24;
    let n = vertices.len();
    let mut total = 0.0;
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        // Triangle (0, a, b) split into SUB² similar sub-triangles.
        let area = 0.5 * geom::cross(a, b);
        let da = a / SUB as f64;
        let db = b / SUB as f64;
        let sub_area = area / (SUB * SUB) as f64;
        for j in 0..SUB {
            for k in 0..SUB - j {
                // Upward sub-triangle with corners (j,k), (j+1,k), (j,k+1).
                let p = da * (j as f64 + 1.0 / 3.0) + db * (k as f64 + 1.0 / 3.0);
                total += sub_area * p.length();
                if k + 1 < SUB - j {
                    // Downward sub-triangle (j+1,k), (j,k+1), (j+1,k+1).
                    let q = da * (j as f64 + 2.0 / 3.0) + db * (k as f64 + 2.0 / 3.0);
                    total += sub_area * q.length();
                }
            }
        }
    }
    total
}

/// Support points (body frame, m) and their normal loads (N) for a body of `weight` N.
pub fn support_points(shape: &Shape, weight: f64) -> (Vec<DVec2>, Vec<f64>) {
    match centred_vertices(shape) {
        None => {
            // A ring at 2/3 of the radius spins with exactly the torque of uniform pressure.
            let Shape::Disk { radius } = shape else {
                unreachable!("only disks have no vertices")
            };
            const RING: usize = 8;
            let pts = (0..RING)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / RING as f64;
                    DVec2::from_angle(a) * (2.0 / 3.0 * radius)
                })
                .collect();
            (pts, vec![weight / RING as f64; RING])
        }
        Some(v) => {
            let area = crate::model::Shape::area(shape);
            let target = polar_first_moment(&v) / area; // mean |r| under uniform pressure
            let scale = v.iter().fold(0.0f64, |m, p| m.max(p.length()));
            let vertex_sum: DVec2 = v.iter().copied().sum();
            let (pts, loads): (Vec<DVec2>, Vec<f64>) = if vertex_sum.length() <= 1e-9 * scale {
                // Symmetric outline (rectangles, regular polygons): one point per corner,
                // equal loads.
                let w = 1.0 / v.len() as f64;
                (v.clone(), vec![w; v.len()])
            } else {
                // General outline: the centroid of each fan triangle, loaded by its area.
                let n = v.len();
                let mut pts = Vec::with_capacity(n);
                let mut loads = Vec::with_capacity(n);
                for i in 0..n {
                    let (a, b) = (v[i], v[(i + 1) % n]);
                    pts.push((a + b) / 3.0);
                    loads.push(0.5 * geom::cross(a, b) / area);
                }
                (pts, loads)
            };
            let mean: f64 = pts.iter().zip(&loads).map(|(p, w)| w * p.length()).sum();
            let s = target / mean;
            (
                pts.into_iter().map(|p| p * s).collect(),
                loads.into_iter().map(|w| w * weight).collect(),
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_support_points_spin_like_uniform_pressure() {
        // Mean distance from the centre of a unit square: (√2 + ln(1+√2))/6 ≈ 0.382598.
        let shape = Shape::Rectangle {
            length: 1.0,
            width: 1.0,
        };
        let (pts, loads) = support_points(&shape, 4.0);
        assert_eq!(pts.len(), 4);
        let exact = (2f64.sqrt() + (1.0 + 2f64.sqrt()).ln()) / 6.0;
        let got: f64 = pts
            .iter()
            .zip(&loads)
            .map(|(p, w)| w * p.length())
            .sum::<f64>()
            / 4.0;
        // Midpoint quadrature on 24² sub-triangles per fan triangle: 0.03 % measured.
        assert!((got - exact).abs() < 1e-3 * exact, "{got} vs {exact}");
    }

    #[test]
    fn polygon_inertia_matches_rectangle() {
        let poly = geom::ConvexPolygon::rectangle(2.0, 0.5).unwrap();
        let a = inertia(&Shape::Polygon(poly), 3.0);
        let b = inertia(
            &Shape::Rectangle {
                length: 2.0,
                width: 0.5,
            },
            3.0,
        );
        assert!((a - b).abs() < 1e-12);
    }

    #[test]
    fn asymmetric_polygon_loads_centre_on_centroid() {
        let tri = geom::ConvexPolygon::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(0.0, 1.0),
        ])
        .unwrap();
        let (pts, loads) = support_points(&Shape::Polygon(tri), 10.0);
        let total: f64 = loads.iter().sum();
        let moment: DVec2 = pts.iter().zip(&loads).map(|(p, w)| *p * *w).sum();
        assert!((total - 10.0).abs() < 1e-12);
        assert!(moment.length() < 1e-12);
    }
}
