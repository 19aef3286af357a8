//! The V5 baseline's pick point: pose-unaware, the highest *locally graspable* point of the
//! source bin's cloud, i.e. one with a flat, near-horizontal patch of the cup's size around it.
//!
//! No segmentation and no model: candidates are the highest point of each 1 cm cell, tried
//! highest first; a candidate passes when the points within the cup radius are numerous, fit a
//! plane (least squares) whose tilt is small and from which at most a tenth stray by more than
//! the flatness tolerance (a depth camera's flying pixels and quantisation steps would reject
//! every real face if none might), and surround the candidate on all sides (no edge or hole
//! under the lip).

use tightpack_workcell::ColumnGrid;
use tightpack_workcell::PickPoint;
use tightpack_workcell::PlaneFit;
use tightpack_workcell::nalgebra::{Point3, Vector2, Vector3};

/// How far the column query around a candidate reaches beyond the lip, metres: the exact test
/// decides, and a query a hair wider than the lip cannot miss a point the test keeps.
const QUERY_PAD: f64 = 1e-6;

/// Settings of [`locally_graspable_point`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspableParams {
    /// The cup's lip radius, metres.
    pub cup_radius: f64,
    /// Largest distance of a point under the lip from the fitted plane, metres.
    pub flatness_tolerance: f64,
    /// Largest tilt of the patch from horizontal, radians.
    pub max_tilt: f64,
    /// Fewest points under the lip (holes in the depth are not a seal).
    pub min_points: usize,
    /// Side of the candidate cells, metres.
    pub cell: f64,
}

impl Default for GraspableParams {
    fn default() -> Self {
        GraspableParams {
            cup_radius: 0.01,
            flatness_tolerance: 0.002,
            max_tilt: 20f64.to_radians(),
            min_points: 12,
            cell: 0.01,
        }
    }
}

/// The highest locally graspable point of `points`, or `None` when no patch passes.
pub fn locally_graspable_point(
    points: &[Point3<f64>],
    params: &GraspableParams,
) -> Option<PickPoint> {
    if points.is_empty() || params.cell <= 0.0 {
        return None;
    }
    // The highest point of each cell, as candidates.
    let mut cells: std::collections::BTreeMap<(i64, i64), usize> =
        std::collections::BTreeMap::new();
    for (i, p) in points.iter().enumerate() {
        if !p.coords.iter().all(|v| v.is_finite()) {
            continue;
        }
        let key = (
            (p.x / params.cell).floor() as i64,
            (p.y / params.cell).floor() as i64,
        );
        let entry = cells.entry(key).or_insert(i);
        if points[*entry].z < p.z {
            *entry = i;
        }
    }
    let mut candidates: Vec<usize> = cells.into_values().collect();
    candidates.sort_by(|a, b| points[*b].z.total_cmp(&points[*a].z).then(a.cmp(b)));
    let r2 = params.cup_radius * params.cup_radius;
    let cos_tilt = params.max_tilt.cos();
    // Every candidate's patch is read from columns of the cloud built once, not from a scan
    // of the whole cloud per candidate; the patch's points come in the cloud's order, so the
    // plane fitted to them is the one a scan gives.
    let grid = ColumnGrid::new(points, params.cell);
    let reach = params.cup_radius + QUERY_PAD;
    let mut patch: Vec<Point3<f64>> = Vec::new();
    for c in candidates {
        let centre = points[c];
        // Points under the lip: within the radius in xy, and near the candidate's height.
        let under_lip = |p: &Point3<f64>| {
            (p.xy() - centre.xy()).norm_squared() <= r2
                && (p.z - centre.z).abs() <= params.cup_radius
        };
        let around = Vector2::repeat(reach);
        patch.clear();
        patch.extend(
            grid.select(
                centre.xy().coords - around,
                centre.xy().coords + around,
                centre.z - reach,
                centre.z + reach,
                under_lip,
            )
            .into_iter()
            .map(|i| points[i]),
        );
        if patch.len() < params.min_points {
            continue;
        }
        if !surrounds(&patch, &centre, params.cup_radius) {
            continue;
        }
        let Some((mean, normal)) = plane_of(&patch) else {
            continue;
        };
        if normal.z < cos_tilt {
            continue;
        }
        let flat = patch
            .iter()
            .filter(|p| normal.dot(&(*p - mean)).abs() <= params.flatness_tolerance)
            .count()
            >= (0.9 * patch.len() as f64).ceil() as usize;
        if !flat {
            continue;
        }
        // The contact is the candidate projected onto the patch plane.
        let position = centre - normal * normal.dot(&(centre - mean));
        return Some(PickPoint {
            position,
            normal,
            flat_radius: params.cup_radius,
            score: position.z,
        });
    }
    None
}

/// `true` when each of eight sectors around `centre` has a point beyond three quarters of the
/// radius: the whole lip rests on the surface (an object's edge or a hole empties a sector).
fn surrounds(patch: &[Point3<f64>], centre: &Point3<f64>, radius: f64) -> bool {
    let mut seen = [false; 8];
    for p in patch {
        let d = p.xy() - centre.xy();
        if d.norm() < 0.75 * radius {
            continue;
        }
        let angle = d.y.atan2(d.x) + std::f64::consts::PI;
        let sector = ((angle / std::f64::consts::FRAC_PI_4) as usize).min(7);
        seen[sector] = true;
    }
    seen.iter().all(|s| *s)
}

/// The least-squares plane of `points`, its normal up: the centroid and the normal.
fn plane_of(points: &[Point3<f64>]) -> Option<(Point3<f64>, Vector3<f64>)> {
    let plane = PlaneFit::fit(points)?.plane().turned_up();
    Some((plane.point, plane.normal))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn patch(cx: f64, cy: f64, z: impl Fn(f64, f64) -> f64, half: f64) -> Vec<Point3<f64>> {
        let mut points = Vec::new();
        let step = 0.002;
        let n = (2.0 * half / step) as i64;
        for i in 0..=n {
            for j in 0..=n {
                let x = cx - half + i as f64 * step;
                let y = cy - half + j as f64 * step;
                points.push(Point3::new(x, y, z(x, y)));
            }
        }
        points
    }

    #[test]
    fn the_highest_flat_patch_wins_over_a_higher_ridge() {
        // A ridge (a box edge seen at 45°) peaking at z = 0.08, and a flat top at z = 0.05.
        let mut points = patch(0.0, 0.0, |x, _| 0.08 - x.abs(), 0.02);
        points.extend(patch(0.1, 0.0, |_, _| 0.05, 0.03));
        let p = locally_graspable_point(&points, &GraspableParams::default()).expect("flat top");
        assert!((p.position.z - 0.05).abs() < 1e-9);
        assert!((p.position.x - 0.1).abs() <= 0.03 - 0.01 + 1e-9);
        assert!((p.normal - Vector3::z()).norm() < 1e-9);
    }

    /// A flat top with a few depth outliers (5 mm off, as flying pixels are) is still a
    /// graspable face; the same top with every fourth point off is not.
    #[test]
    fn a_few_stray_depth_samples_do_not_spoil_a_flat_face() {
        let with_strays = |every: usize| {
            let mut points = patch(0.0, 0.0, |_, _| 0.04, 0.03);
            for (i, p) in points.iter_mut().enumerate() {
                if i % every == 0 {
                    p.z += 0.005;
                }
            }
            points
        };
        let p = locally_graspable_point(&with_strays(40), &GraspableParams::default())
            .expect("flat top");
        assert!((p.position.z - 0.04).abs() < 0.001, "{p:?}");
        assert!(locally_graspable_point(&with_strays(4), &GraspableParams::default()).is_none());
    }

    #[test]
    fn a_slightly_tilted_top_is_graspable_along_its_normal() {
        let points = patch(0.0, 0.0, |x, _| 0.04 + 0.2 * x, 0.03);
        let p = locally_graspable_point(&points, &GraspableParams::default()).expect("tilted top");
        let expected = Vector3::new(-0.2, 0.0, 1.0).normalize();
        assert!((p.normal - expected).norm() < 1e-6);
    }

    #[test]
    fn rough_or_sparse_surfaces_are_not_graspable() {
        // A 5 mm sawtooth everywhere.
        let points = patch(
            0.0,
            0.0,
            |x, _| {
                0.03 + if ((x * 1000.0) as i64 / 4) % 2 == 0 {
                    0.0
                } else {
                    0.005
                }
            },
            0.03,
        );
        assert!(locally_graspable_point(&points, &GraspableParams::default()).is_none());
        // Too few points under the lip.
        let sparse = vec![Point3::new(0.0, 0.0, 0.03), Point3::new(0.005, 0.0, 0.03)];
        assert!(locally_graspable_point(&sparse, &GraspableParams::default()).is_none());
    }
}
