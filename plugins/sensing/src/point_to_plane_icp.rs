//! Point-to-plane ICP of observed points against a cuboid model's surface.
//!
//! Each iteration takes every observed point into the model frame, pairs it with the closest
//! point of the box surface and that face's normal, and solves the linearised point-to-plane
//! least squares for a small rigid motion (Chen and Medioni, 1991), damped so that directions the
//! points do not constrain (the in-plane shift when only a top face is seen) stay where the
//! initial estimate put them. Pairs farther apart than the outlier distance are left out.

use tightpack_workcell::nalgebra::{Isometry3, Matrix6, Point3, Vector3, Vector6};
use tightpack_workcell::{CuboidModel, Pose};

/// Settings of the ICP refinement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointToPlaneIcp {
    /// Iterations at most.
    pub iterations: usize,
    /// Pairs with a larger residual (metres) are outliers.
    pub outlier_distance: f64,
    /// Residual (metres) within which a point is an inlier for the confidence.
    pub inlier_distance: f64,
    /// Levenberg damping, relative to the mean diagonal of the normal equations.
    pub damping: f64,
}

impl Default for PointToPlaneIcp {
    fn default() -> Self {
        PointToPlaneIcp {
            iterations: 8,
            outlier_distance: 0.006,
            inlier_distance: 0.003,
            damping: 1e-3,
        }
    }
}

/// The result of an ICP refinement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IcpResult {
    /// The refined `base_from_object`.
    pub pose: Pose,
    /// Fraction of points within the inlier distance of the surface at the refined pose.
    pub inlier_fraction: f64,
    /// Root-mean-square residual of the inliers, metres.
    pub rms: f64,
}

/// The closest point of the box surface to `p` (model frame) and the outward normal there.
pub fn closest_on_box(half: &Vector3<f64>, p: &Point3<f64>) -> (Point3<f64>, Vector3<f64>) {
    let (q, face) = closest_on_box_face(half, p);
    (q, face_normal(face))
}

/// The outward normal of face `k` of the box (`k = 2·axis + 1` on the positive side).
fn face_normal(face: usize) -> Vector3<f64> {
    let mut n = Vector3::zeros();
    n[face / 2] = if face % 2 == 1 { 1.0 } else { -1.0 };
    n
}

/// [`closest_on_box`] with the normal given as its face (`2·axis`, plus 1 on the positive
/// side), so that the caller can look the face's normal in the base frame up.
fn closest_on_box_face(half: &Vector3<f64>, p: &Point3<f64>) -> (Point3<f64>, usize) {
    let inside = (0..3).all(|k| p[k].abs() <= half[k]);
    let mut q = *p;
    if inside {
        // Project onto the nearest face.
        let (k, _) = (0..3)
            .map(|k| (k, half[k] - p[k].abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((2, 0.0));
        let positive = p[k] >= 0.0;
        q[k] = if positive { half[k] } else { -half[k] };
        return (q, 2 * k + usize::from(positive));
    }
    for k in 0..3 {
        q[k] = p[k].clamp(-half[k], half[k]);
    }
    // The face the point is most outside of gives the normal.
    let (k, _) = (0..3)
        .map(|k| (k, p[k].abs() - half[k]))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((2, 0.0));
    (q, 2 * k + usize::from(p[k] >= 0.0))
}

impl PointToPlaneIcp {
    /// Refines `initial` so that `model`'s surface passes through `points` (base frame).
    pub fn refine(&self, model: &CuboidModel, points: &[Point3<f64>], initial: &Pose) -> IcpResult {
        let half = model.half_extents();
        let mut pose = *initial;
        if points.is_empty() {
            return IcpResult {
                pose,
                inlier_fraction: 0.0,
                rms: 0.0,
            };
        }
        let centroid =
            points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / points.len() as f64;
        for _ in 0..self.iterations {
            // The normal equations JᵀJ and Jᵀr, summed point by point in point order. JᵀJ is
            // symmetric (entry (a, b) sums j[a]·j[b], entry (b, a) the same products), so
            // only its upper triangle is summed and then mirrored: the same matrix to the
            // bit as `jtj += j * jᵀ` for every point, with 21 products a point instead of 36.
            let mut upper = [0.0f64; 21];
            let mut jtr = [0.0f64; 6];
            let mut used = 0usize;
            // The six face normals in the base frame, each rotated as a point's would be (the
            // same product of the same operands, so the same bits), once an iteration.
            let normals: [Vector3<f64>; 6] =
                std::array::from_fn(|face| pose.rotation * face_normal(face));
            for p in points {
                let pm = pose.inverse_transform_point(p);
                let (qm, face) = closest_on_box_face(&half, &pm);
                let (q, n) = (pose * qm, normals[face]);
                let r = n.dot(&(p - q));
                if r.abs() > self.outlier_distance {
                    continue;
                }
                // Motion about the points' centroid keeps rotation and translation decoupled.
                let arm = q.coords - centroid;
                let moment = arm.cross(&n);
                let j = [moment.x, moment.y, moment.z, n.x, n.y, n.z];
                let mut k = 0;
                for a in 0..6 {
                    for b in a..6 {
                        upper[k] += j[a] * j[b];
                        k += 1;
                    }
                    jtr[a] += j[a] * r;
                }
                used += 1;
            }
            if used < 6 {
                break;
            }
            let mut jtj = Matrix6::zeros();
            let mut k = 0;
            for a in 0..6 {
                for b in a..6 {
                    jtj[(a, b)] = upper[k];
                    jtj[(b, a)] = upper[k];
                    k += 1;
                }
            }
            let jtr = Vector6::from(jtr);
            let lambda = self.damping * jtj.trace() / 6.0;
            let system = jtj + Matrix6::identity() * lambda;
            let Some(step) = system.cholesky().map(|c| c.solve(&jtr)) else {
                break;
            };
            let omega = Vector3::new(step[0], step[1], step[2]);
            let t = Vector3::new(step[3], step[4], step[5]);
            // The motion rotates about the centroid: x ↦ R(x − c) + c + t.
            let about_centroid = Isometry3::translation(centroid.x, centroid.y, centroid.z)
                * Isometry3::new(t, omega)
                * Isometry3::translation(-centroid.x, -centroid.y, -centroid.z);
            pose = about_centroid * pose;
            if omega.norm() < 1e-6 && t.norm() < 1e-7 {
                break;
            }
        }
        let (mut inliers, mut sq) = (0usize, 0.0);
        for p in points {
            let pm = pose.inverse_transform_point(p);
            let (qm, _) = closest_on_box_face(&half, &pm);
            let d = (pm - qm).norm();
            if d <= self.inlier_distance {
                inliers += 1;
                sq += d * d;
            }
        }
        IcpResult {
            pose,
            inlier_fraction: inliers as f64 / points.len() as f64,
            rms: if inliers > 0 {
                (sq / inliers as f64).sqrt()
            } else {
                0.0
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tightpack_workcell::nalgebra::{Translation3, UnitQuaternion};
    use tightpack_workcell::test_support::soap;

    #[test]
    fn recovers_a_small_offset_from_three_faces() {
        let model = soap();
        let truth = Pose::from_parts(
            Translation3::new(0.5, 0.1, 0.05),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4),
        );
        // Points on the +z, +x and +y faces (what a camera above and to the side sees).
        let h = model.half_extents();
        let mut pts = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                let (a, b) = (i as f64 / 19.0 * 2.0 - 1.0, j as f64 / 19.0 * 2.0 - 1.0);
                pts.push(truth * Point3::new(a * h.x, b * h.y, h.z));
                pts.push(truth * Point3::new(h.x, a * h.y, b * h.z));
                pts.push(truth * Point3::new(a * h.x, h.y, b * h.z));
            }
        }
        let initial = Pose::from_parts(
            Translation3::new(0.502, 0.099, 0.051),
            UnitQuaternion::from_euler_angles(0.01, -0.01, 0.42),
        );
        let result = PointToPlaneIcp::default().refine(&model, &pts, &initial);
        assert!((result.pose.translation.vector - truth.translation.vector).norm() < 1e-5);
        assert!(result.pose.rotation.angle_to(&truth.rotation) < 1e-4);
        assert!(result.inlier_fraction > 0.999);
    }

    /// `refine` as it was first written, with `jtj += j * jᵀ` per point.
    fn refine_with_full_products(
        icp: &PointToPlaneIcp,
        model: &CuboidModel,
        points: &[Point3<f64>],
        initial: &Pose,
    ) -> IcpResult {
        let half = model.half_extents();
        let mut pose = *initial;
        if points.is_empty() {
            return IcpResult {
                pose,
                inlier_fraction: 0.0,
                rms: 0.0,
            };
        }
        let centroid =
            points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / points.len() as f64;
        for _ in 0..icp.iterations {
            let mut jtj = Matrix6::zeros();
            let mut jtr = Vector6::zeros();
            let mut used = 0usize;
            for p in points {
                let pm = pose.inverse_transform_point(p);
                let (qm, nm) = closest_on_box(&half, &pm);
                let (q, n) = (pose * qm, pose.rotation * nm);
                let r = n.dot(&(p - q));
                if r.abs() > icp.outlier_distance {
                    continue;
                }
                // Motion about the points' centroid keeps rotation and translation decoupled.
                let arm = q.coords - centroid;
                let j = Vector6::new(
                    arm.cross(&n).x,
                    arm.cross(&n).y,
                    arm.cross(&n).z,
                    n.x,
                    n.y,
                    n.z,
                );
                jtj += j * j.transpose();
                jtr += j * r;
                used += 1;
            }
            if used < 6 {
                break;
            }
            let lambda = icp.damping * jtj.trace() / 6.0;
            let system = jtj + Matrix6::identity() * lambda;
            let Some(step) = system.cholesky().map(|c| c.solve(&jtr)) else {
                break;
            };
            let omega = Vector3::new(step[0], step[1], step[2]);
            let t = Vector3::new(step[3], step[4], step[5]);
            // The motion rotates about the centroid: x ↦ R(x − c) + c + t.
            let about_centroid = Isometry3::translation(centroid.x, centroid.y, centroid.z)
                * Isometry3::new(t, omega)
                * Isometry3::translation(-centroid.x, -centroid.y, -centroid.z);
            pose = about_centroid * pose;
            if omega.norm() < 1e-6 && t.norm() < 1e-7 {
                break;
            }
        }
        let (mut inliers, mut sq) = (0usize, 0.0);
        for p in points {
            let pm = pose.inverse_transform_point(p);
            let (qm, _) = closest_on_box(&half, &pm);
            let d = (pm - qm).norm();
            if d <= icp.inlier_distance {
                inliers += 1;
                sq += d * d;
            }
        }
        IcpResult {
            pose,
            inlier_fraction: inliers as f64 / points.len() as f64,
            rms: if inliers > 0 {
                (sq / inliers as f64).sqrt()
            } else {
                0.0
            },
        }
    }

    #[test]
    fn the_upper_triangle_gives_the_full_products_result() {
        let model = soap();
        let truth = Pose::from_parts(
            Translation3::new(0.3, -0.1, 0.04),
            UnitQuaternion::from_euler_angles(0.1, -0.05, 1.1),
        );
        let h = model.half_extents();
        let mut pts = Vec::new();
        for i in 0..30 {
            for j in 0..20 {
                let (a, b) = (i as f64 / 29.0 * 2.0 - 1.0, j as f64 / 19.0 * 2.0 - 1.0);
                // Bumps of a millimetre or so, some beyond the outlier distance.
                let bump = 0.0013 * ((i * 7 + j * 3) % 11) as f64 - 0.004;
                pts.push(truth * Point3::new(a * h.x, b * h.y, h.z + bump));
                pts.push(truth * Point3::new(h.x + bump, a * h.y, b * h.z));
            }
        }
        let initial = Pose::from_parts(
            Translation3::new(0.303, -0.098, 0.041),
            UnitQuaternion::from_euler_angles(0.12, -0.04, 1.13),
        );
        let icp = PointToPlaneIcp::default();
        let a = icp.refine(&model, &pts, &initial);
        let b = refine_with_full_products(&icp, &model, &pts, &initial);
        let bits = |r: &IcpResult| {
            let (t, q) = (r.pose.translation.vector, r.pose.rotation.coords);
            [t.x, t.y, t.z, q.x, q.y, q.z, q.w, r.inlier_fraction, r.rms].map(f64::to_bits)
        };
        assert_eq!(bits(&a), bits(&b));
        assert!(
            a.inlier_fraction > 0.3 && a.inlier_fraction < 1.0,
            "{}",
            a.inlier_fraction
        );
    }
}
