//! The rectangle a box face shows in its plane: orientation, extents, and which of its edges
//! are real edges and which are hidden under something else.
//!
//! A first estimate is the minimum-area rectangle of the convex hull of the face's points
//! (rotating calipers over the hull edges). It is refined on the face's boundary pixels: each
//! is assigned to the nearest side, the common orientation is the count-weighted mean of the
//! sides' line directions (taken modulo a quarter turn), and each side sits at the median of its
//! points. A side is *occluded* when, just outside it, the image sees something above the face's
//! plane (the box lies partly under another one); its position is then not the face's edge.

use tightpack_workcell::nalgebra::{Point2, Point3, Vector2, Vector3};

use crate::{OrganisedCloud, PlaneFit};

/// The sides of a [`FaceRectangle`], in this order: `−u, +u, −v, +v`.
pub const RECTANGLE_SIDES: usize = 4;

/// The rectangle fitted to one visible face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceRectangle {
    /// Centre of the rectangle on the face's plane, base frame.
    pub centre: Point3<f64>,
    /// Unit normal of the face, towards the camera.
    pub normal: Vector3<f64>,
    /// Unit in-plane direction of the rectangle's first side pair.
    pub axis_u: Vector3<f64>,
    /// Unit in-plane direction of the second side pair (`normal × axis_u`).
    pub axis_v: Vector3<f64>,
    /// Observed length along `axis_u`, metres.
    pub extent_u: f64,
    /// Observed length along `axis_v`, metres.
    pub extent_v: f64,
    /// Per side (`−u, +u, −v, +v`): `true` when the side is hidden under something higher.
    pub occluded: [bool; RECTANGLE_SIDES],
    /// Boundary pixels that supported each side.
    pub side_support: [usize; RECTANGLE_SIDES],
}

/// Convex hull of 2D points (Andrew's monotone chain), counter-clockwise, no repeated point.
pub(crate) fn convex_hull(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut pts = sorted_by_total_order(points);
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut hull: Vec<Point2<f64>> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point2<f64>>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for p in iter {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(*p);
        }
        hull.pop();
    }
    hull
}

/// `points` sorted by (x, y) in [`f64::total_cmp`]'s order, through integer keys that order
/// as it does (one comparison of two words a pair, not two float-order transforms). Unstable
/// is exact here: equal keys are points with the same bits.
fn sorted_by_total_order(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut keys: Vec<u128> = points
        .iter()
        .map(|p| u128::from(order_key(p.x)) << 64 | u128::from(order_key(p.y)))
        .collect();
    keys.sort_unstable();
    keys.iter()
        .map(|&k| Point2::new(from_order_key((k >> 64) as u64), from_order_key(k as u64)))
        .collect()
}

/// An unsigned key that orders as [`f64::total_cmp`]: `total_cmp` compares the bits as a
/// signed integer with the magnitude bits of negative values flipped; flipping the sign bit
/// too turns that signed order into the unsigned one.
fn order_key(x: f64) -> u64 {
    let bits = x.to_bits();
    bits ^ ((((bits as i64) >> 63) as u64) >> 1) ^ (1 << 63)
}

/// The float whose [`order_key`] is `key`.
fn from_order_key(key: u64) -> f64 {
    let bits = key ^ (1 << 63);
    f64::from_bits(bits ^ ((((bits as i64) >> 63) as u64) >> 1))
}

/// The angle in `[0, π/2)` of the minimum-area rectangle enclosing the hull.
pub(crate) fn min_area_angle(hull: &[Point2<f64>]) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..hull.len() {
        let e = hull[(k + 1) % hull.len()] - hull[k];
        if e.norm() < 1e-12 {
            continue;
        }
        let theta = e.y.atan2(e.x).rem_euclid(std::f64::consts::FRAC_PI_2);
        let (u, v) = (
            Vector2::new(theta.cos(), theta.sin()),
            Vector2::new(-theta.sin(), theta.cos()),
        );
        let (mut lo_u, mut hi_u, mut lo_v, mut hi_v) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in hull {
            let (a, b) = (p.coords.dot(&u), p.coords.dot(&v));
            lo_u = lo_u.min(a);
            hi_u = hi_u.max(a);
            lo_v = lo_v.min(b);
            hi_v = hi_v.max(b);
        }
        let area = (hi_u - lo_u) * (hi_v - lo_v);
        if area < best.0 {
            best = (area, theta);
        }
    }
    best.1
}

/// The upper median of `values` (reordered): a selection, the value a sort would put there.
fn median(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let middle = values.len() / 2;
    let (_, &mut m, _) = values.select_nth_unstable_by(middle, f64::total_cmp);
    Some(m)
}

/// Fits the face rectangle of the facet made of `pixels` (all valid in `cloud`), on `plane`.
///
/// `membership` tells whether a pixel belongs to the face (to find its boundary pixels). Returns
/// `None` for fewer than 10 pixels.
pub fn fit_face_rectangle(
    cloud: &OrganisedCloud,
    pixels: &[usize],
    plane: &PlaneFit,
    membership: impl Fn(usize) -> bool,
) -> Option<FaceRectangle> {
    if pixels.len() < 10 {
        return None;
    }
    let (e1, e2) = plane.basis();
    let to_2d = |p: &Point3<f64>| {
        let d = p - plane.centroid;
        Point2::new(d.dot(&e1), d.dot(&e2))
    };
    let planar: Vec<Point2<f64>> = pixels.iter().map(|&i| to_2d(&cloud.points[i])).collect();
    let hull = convex_hull(&planar);
    if hull.len() < 3 {
        return None;
    }
    let mut theta = min_area_angle(&hull);
    let boundary = boundary_pixels(cloud, pixels, &planar, membership);
    let mut bounds = [0.0f64; RECTANGLE_SIDES];
    let mut support = [0usize; RECTANGLE_SIDES];
    let mut occluded = [false; RECTANGLE_SIDES];
    const BAND: f64 = 0.004;
    const CORNER: f64 = 0.006;
    for round in 0..3 {
        let (u, v) = (
            Vector2::new(theta.cos(), theta.sin()),
            Vector2::new(-theta.sin(), theta.cos()),
        );
        let (mut lo_u, mut hi_u, mut lo_v, mut hi_v) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in &hull {
            let (a, b) = (p.coords.dot(&u), p.coords.dot(&v));
            lo_u = lo_u.min(a);
            hi_u = hi_u.max(a);
            lo_v = lo_v.min(b);
            hi_v = hi_v.max(b);
        }
        if round > 0 {
            // Keep the medians of the previous round: they are robust to a stray hull point.
            lo_u = if support[0] > 0 { bounds[0] } else { lo_u };
            hi_u = if support[1] > 0 { bounds[1] } else { hi_u };
            lo_v = if support[2] > 0 { bounds[2] } else { lo_v };
            hi_v = if support[3] > 0 { bounds[3] } else { hi_v };
        }
        let extremes = [lo_u, hi_u, lo_v, hi_v];
        let mut side_points: [Vec<(usize, f64, f64)>; RECTANGLE_SIDES] = Default::default();
        for (pixel, q) in &boundary {
            let (a, b) = (q.coords.dot(&u), q.coords.dot(&v));
            let distances = [
                (a - lo_u).abs(),
                (a - hi_u).abs(),
                (b - lo_v).abs(),
                (b - hi_v).abs(),
            ];
            let (side, d) = distances
                .iter()
                .enumerate()
                .min_by(|x, y| x.1.total_cmp(y.1))
                .map(|(s, d)| (s, *d))
                .unwrap_or((0, f64::MAX));
            let along = if side < 2 { b } else { a };
            let (lo, hi) = if side < 2 { (lo_v, hi_v) } else { (lo_u, hi_u) };
            if d <= BAND && along > lo + CORNER && along < hi - CORNER {
                let across = if side < 2 { a } else { b };
                side_points[side].push((*pixel, across, along));
            }
        }
        // Occlusion: look just outside each side for a surface above the face.
        for s in 0..RECTANGLE_SIDES {
            let outward2 = match s {
                0 => -u,
                1 => u,
                2 => -v,
                _ => v,
            };
            let outward = e1 * outward2.x + e2 * outward2.y;
            occluded[s] = side_occluded(cloud, plane, &outward, &side_points[s]);
        }
        // Orientation from the sides' directions (occluded sides follow the occluder, not the face).
        let (mut sin_sum, mut cos_sum) = (0.0, 0.0);
        for s in 0..RECTANGLE_SIDES {
            support[s] = side_points[s].len();
            let mut across: Vec<f64> = side_points[s].iter().map(|p| p.1).collect();
            bounds[s] = median(&mut across).unwrap_or(extremes[s]);
            if occluded[s] || side_points[s].len() < 8 {
                continue;
            }
            if let Some((delta, weight)) = side_turn(s, &side_points[s]) {
                sin_sum += weight * (4.0 * delta).sin();
                cos_sum += weight * (4.0 * delta).cos();
            }
        }
        if cos_sum > 0.0 {
            theta += sin_sum.atan2(cos_sum) / 4.0;
        }
    }
    let (u2, v2) = (
        Vector2::new(theta.cos(), theta.sin()),
        Vector2::new(-theta.sin(), theta.cos()),
    );
    let axis_u = (e1 * u2.x + e2 * u2.y).normalize();
    let axis_v = plane.normal.cross(&axis_u);
    let (cu, cv) = ((bounds[0] + bounds[1]) / 2.0, (bounds[2] + bounds[3]) / 2.0);
    let centre2 = u2 * cu + v2 * cv;
    Some(FaceRectangle {
        centre: plane.centroid + e1 * centre2.x + e2 * centre2.y,
        normal: plane.normal,
        axis_u,
        axis_v,
        extent_u: (bounds[1] - bounds[0]).max(0.0),
        extent_v: (bounds[3] - bounds[2]).max(0.0),
        occluded,
        side_support: support,
    })
}

/// The pixels of the facet on its boundary (the image border, or a 4-neighbour outside the
/// face), with their points in the face plane.
fn boundary_pixels(
    cloud: &OrganisedCloud,
    pixels: &[usize],
    planar: &[Point2<f64>],
    membership: impl Fn(usize) -> bool,
) -> Vec<(usize, Point2<f64>)> {
    pixels
        .iter()
        .zip(planar)
        .filter(|(i, _)| {
            let (r, c) = (**i / cloud.width, **i % cloud.width);
            r == 0
                || c == 0
                || r + 1 == cloud.height
                || c + 1 == cloud.width
                || cloud.neighbours4(**i).any(|j| !membership(j))
        })
        .map(|(i, q)| (*i, *q))
        .collect()
}

/// Whether a side is occluded: probing just outside it (from every third of its boundary
/// points, along `outward`) finds a surface above the face's plane more often than below.
fn side_occluded(
    cloud: &OrganisedCloud,
    plane: &PlaneFit,
    outward: &Vector3<f64>,
    side_points: &[(usize, f64, f64)],
) -> bool {
    let (mut above, mut below) = (0usize, 0usize);
    for (pixel, _, _) in side_points.iter().step_by(3) {
        // Step outwards until the image shows something off the face's plane (the
        // band next to an edge may be left out of the facet while still on its plane).
        for step in 1..=4 {
            let probe = cloud.points[*pixel] + outward * (0.004 * step as f64);
            let Some(j) = cloud.pixel_of(&probe) else {
                break;
            };
            if cloud.depth[j] <= 0.0 {
                continue;
            }
            let d = plane.distance(&cloud.points[j]);
            if d > 0.004 {
                above += 1;
                break;
            }
            if d < -0.004 {
                below += 1;
                break;
            }
        }
    }
    above > below
}

/// The turn of side `s` from its axis and its weight, from the least-squares slope of its
/// points' `(pixel, across, along)` coordinates; `None` when they do not spread along it.
fn side_turn(s: usize, side_points: &[(usize, f64, f64)]) -> Option<(f64, f64)> {
    let n = side_points.len() as f64;
    let (ma, mb) = side_points
        .iter()
        .fold((0.0, 0.0), |acc, p| (acc.0 + p.2 / n, acc.1 + p.1 / n));
    let (mut sab, mut saa) = (0.0, 0.0);
    for p in side_points {
        sab += (p.2 - ma) * (p.1 - mb);
        saa += (p.2 - ma) * (p.2 - ma);
    }
    if saa <= 1e-12 {
        return None;
    }
    let slope = sab / saa;
    // For a u-side, across = a grows along v when the side is turned by −atan(slope).
    let delta = if s < 2 { -slope.atan() } else { slope.atan() };
    Some((delta, n * saa))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The keys order as `total_cmp` and give back the very bits, on the special values and
    /// on pseudo-random bit patterns (NaNs of both signs included).
    #[test]
    fn order_keys_order_as_total_cmp_and_round_trip() {
        let mut values = vec![
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            f64::from_bits(1),
            -f64::from_bits(1),
            0.0,
            -0.0,
            1.0,
            -1.0,
        ];
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..2000 {
            // xorshift64*: bit patterns spread over every exponent and sign.
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            values.push(f64::from_bits(state.wrapping_mul(0x2545_f491_4f6c_dd1d)));
        }
        for &a in &values {
            assert_eq!(from_order_key(order_key(a)).to_bits(), a.to_bits());
            for &b in values.iter().take(200) {
                assert_eq!(order_key(a).cmp(&order_key(b)), a.total_cmp(&b), "{a} {b}");
            }
        }
        // The hull's sort gives the points of the float sort, bit for bit.
        let points: Vec<Point2<f64>> = values
            .chunks_exact(2)
            .map(|c| Point2::new(c[0], c[1] % 4.0))
            .chain([
                Point2::new(0.0, 1.0),
                Point2::new(-0.0, 1.0),
                Point2::new(0.0, 1.0),
            ])
            .collect();
        let mut by_float = points.clone();
        by_float.sort_unstable_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        let by_key: Vec<(u64, u64)> = sorted_by_total_order(&points)
            .iter()
            .map(|p| (p.x.to_bits(), p.y.to_bits()))
            .collect();
        let expected: Vec<(u64, u64)> = by_float
            .iter()
            .map(|p| (p.x.to_bits(), p.y.to_bits()))
            .collect();
        assert_eq!(by_key, expected);
    }

    #[test]
    fn hull_of_a_square_with_interior_points() {
        let mut pts = vec![
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(0.0, 1.0),
        ];
        pts.push(Point2::new(0.5, 0.5));
        pts.push(Point2::new(0.2, 0.7));
        assert_eq!(convex_hull(&pts).len(), 4);
    }

    #[test]
    fn min_area_angle_of_a_rotated_rectangle() {
        let t = 0.3f64;
        let (u, v) = (
            Vector2::new(t.cos(), t.sin()),
            Vector2::new(-t.sin(), t.cos()),
        );
        let corners: Vec<Point2<f64>> = [(-2.0, -1.0), (2.0, -1.0), (2.0, 1.0), (-2.0, 1.0)]
            .iter()
            .map(|(a, b)| Point2::from(u * *a + v * *b))
            .collect();
        let hull = convex_hull(&corners);
        assert!((min_area_angle(&hull) - t).abs() < 1e-9);
    }
}
