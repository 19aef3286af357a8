//! Where the cup takes a placed object for a pull: the point of its visible top face farthest
//! from the face's seen boundary.
//!
//! The segment's centroid is the middle of what the camera saw. For a face partly hidden by a
//! neighbour or the bin rim, or seen with a missing strip, the centroid can lie a few
//! millimetres from an edge, where the 24 mm cup overhangs it and does not seal ("the cup lip
//! overhangs an edge of face −z by 7.5 mm"). The centre of the largest disc inside the seen
//! points is where the cup has the most face around it.

use tightpack_workcell::nalgebra::Point3;

/// The point of `points` (a top face, base frame) farthest from the boundary of their
/// footprint on a grid of `cell` metres (a chamfer distance transform of the occupied cells),
/// ties broken towards the centroid; its height is the mean height of the points in its cell.
/// `None` for no points or a non-positive cell.
pub fn grip_point(points: &[Point3<f64>], cell: f64) -> Option<Point3<f64>> {
    if points.is_empty() || !(cell > 0.0) {
        return None;
    }
    let (mut lo_x, mut lo_y, mut hi_x, mut hi_y) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for p in points {
        lo_x = lo_x.min(p.x);
        lo_y = lo_y.min(p.y);
        hi_x = hi_x.max(p.x);
        hi_y = hi_y.max(p.y);
    }
    // One empty cell of border all round, so that the footprint's edge has outside neighbours.
    let nx = ((hi_x - lo_x) / cell).floor() as usize + 3;
    let ny = ((hi_y - lo_y) / cell).floor() as usize + 3;
    let index = |p: &Point3<f64>| {
        let i = ((p.x - lo_x) / cell).floor() as usize + 1;
        let j = ((p.y - lo_y) / cell).floor() as usize + 1;
        (i.min(nx - 2), j.min(ny - 2))
    };
    let mut height = vec![(0.0f64, 0u32); nx * ny];
    for p in points {
        let (i, j) = index(p);
        let h = &mut height[i * ny + j];
        h.0 += p.z;
        h.1 += 1;
    }
    // Chamfer distances (1 across, √2 diagonal) from the nearest empty cell, two passes.
    let mut dist: Vec<f64> = height
        .iter()
        .map(|h| if h.1 > 0 { f64::INFINITY } else { 0.0 })
        .collect();
    let diagonal = std::f64::consts::SQRT_2;
    for i in 1..nx - 1 {
        for j in 1..ny - 1 {
            let c = i * ny + j;
            let best = [
                (c - ny, 1.0),
                (c - 1, 1.0),
                (c - ny - 1, diagonal),
                (c - ny + 1, diagonal),
            ]
            .into_iter()
            .map(|(n, w)| dist[n] + w)
            .fold(dist[c], f64::min);
            dist[c] = best;
        }
    }
    for i in (1..nx - 1).rev() {
        for j in (1..ny - 1).rev() {
            let c = i * ny + j;
            let best = [
                (c + ny, 1.0),
                (c + 1, 1.0),
                (c + ny + 1, diagonal),
                (c + ny - 1, diagonal),
            ]
            .into_iter()
            .map(|(n, w)| dist[n] + w)
            .fold(dist[c], f64::min);
            dist[c] = best;
        }
    }
    let n = points.len() as f64;
    let centroid = points
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.x / n, a.1 + p.y / n));
    let centre_of = |i: usize, j: usize| {
        (
            lo_x + (i as f64 - 0.5) * cell,
            lo_y + (j as f64 - 0.5) * cell,
        )
    };
    let mut best: Option<(f64, f64, usize, usize)> = None;
    for i in 1..nx - 1 {
        for j in 1..ny - 1 {
            let c = i * ny + j;
            if height[c].1 == 0 {
                continue;
            }
            let (x, y) = centre_of(i, j);
            let off = (x - centroid.0).powi(2) + (y - centroid.1).powi(2);
            let better = match best {
                None => true,
                Some((d, o, _, _)) => {
                    dist[c] > d + 1e-9 || ((dist[c] - d).abs() <= 1e-9 && off < o)
                }
            };
            if better {
                best = Some((dist[c], off, i, j));
            }
        }
    }
    let (_, _, i, j) = best?;
    let (x, y) = centre_of(i, j);
    let h = height[i * ny + j];
    Some(Point3::new(x, y, h.0 / f64::from(h.1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rectangle(x0: f64, x1: f64, y0: f64, y1: f64) -> Vec<Point3<f64>> {
        let mut points = Vec::new();
        let mut x = x0;
        while x <= x1 {
            let mut y = y0;
            while y <= y1 {
                points.push(Point3::new(x, y, 0.035));
                y += 0.001;
            }
            x += 0.001;
        }
        points
    }

    /// A 90 × 60 mm face with a 40 × 25 mm corner missing (hidden): the centroid moves towards
    /// the seen part's edge, the grip point stays at least a cup radius (12 mm) inside.
    #[test]
    fn the_grip_point_keeps_a_cup_radius_of_face_around_it() {
        let mut points = rectangle(0.0, 0.09, 0.0, 0.06);
        points.retain(|p| !(p.x > 0.05 && p.y > 0.035));
        let grip = grip_point(&points, 0.002).expect("a point");
        let inside = |p: &Point3<f64>| {
            p.x >= 0.0 && p.x <= 0.09 && p.y >= 0.0 && p.y <= 0.06 && !(p.x > 0.05 && p.y > 0.035)
        };
        for k in 0..36 {
            let a = k as f64 * std::f64::consts::TAU / 36.0;
            let rim = Point3::new(grip.x + 0.012 * a.cos(), grip.y + 0.012 * a.sin(), grip.z);
            assert!(
                inside(&rim),
                "rim point {rim:?} of a cup at {grip:?} is off the face"
            );
        }
        assert!((grip.z - 0.035).abs() < 1e-9);
        assert_eq!(grip_point(&[], 0.002), None);
    }
}
