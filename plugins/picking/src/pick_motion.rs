//! The pick's tool waypoints from a [`PickPoint`]: above the point along its normal, a guarded
//! descent along the normal until the cup meets the surface, and a straight lift.

use tightpack_workcell::nalgebra::{Rotation3, Translation3, UnitQuaternion, Vector3};
use tightpack_workcell::{PickPoint, Pose};

/// Settings of [`PickMotion::new`], with the defaults the `Pick` node uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PickParams {
    /// Distance above the surface, along the normal, where the descent starts, metres.
    pub approach_distance: f64,
    /// How far past the surface the guarded descent aims (it stops on contact), metres.
    pub overtravel: f64,
    /// Lift after the vacuum holds, straight up, metres.
    pub lift_height: f64,
}

impl Default for PickParams {
    fn default() -> Self {
        PickParams {
            approach_distance: 0.06,
            overtravel: 0.015,
            lift_height: 0.12,
        }
    }
}

/// The tool poses of a pick, `base_from_tool` (tool z out of the cup).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PickMotion {
    /// Straight above the approach point, the cup pointing down (the wrist turns toward a
    /// tilted face only from here, slowly).
    pub above: Pose,
    /// Above the pick point along its normal.
    pub approach: Pose,
    /// The guarded descent's aim: `overtravel` past the surface.
    pub descend_to: Pose,
    /// The cup on the surface (where the descent should stop).
    pub contact: Pose,
    /// Straight up from the contact.
    pub lift: Pose,
}

/// A tool orientation whose z axis points along `-normal` (into the surface) and whose x axis
/// is as close as possible to the horizontal direction at `yaw`.
pub fn tool_rotation_facing(normal: &Vector3<f64>, yaw: f64) -> UnitQuaternion<f64> {
    let z = -normal.try_normalize(1e-12).unwrap_or(Vector3::z());
    let wanted_x = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
    let mut x = wanted_x - z * wanted_x.dot(&z);
    if x.norm() < 1e-6 {
        // The normal is horizontal along the yaw: any perpendicular will do.
        x = z.cross(&Vector3::z());
    }
    let x = x.normalize();
    let y = z.cross(&x);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[x, y, z]))
}

impl PickMotion {
    /// The waypoints for `pick` with the tool's x axis near `yaw`, the cup square to the face.
    pub fn new(pick: &PickPoint, yaw: f64, params: &PickParams) -> PickMotion {
        PickMotion::along_axis(pick, &pick.normal, yaw, params)
    }

    /// The waypoints for `pick` with the cup's axis along `axis` (out of the face; within the
    /// seal's angle tolerance of the normal, see [`approach_axes`](crate::approach_axes)):
    /// the approach, descent and lift still run along the normal.
    pub fn along_axis(
        pick: &PickPoint,
        axis: &Vector3<f64>,
        yaw: f64,
        params: &PickParams,
    ) -> PickMotion {
        let n = pick.normal.try_normalize(1e-12).unwrap_or(Vector3::z());
        let rotation = tool_rotation_facing(axis, yaw);
        let at = |offset: f64| {
            Pose::from_parts(
                Translation3::from(pick.position.coords + n * offset),
                rotation,
            )
        };
        let contact = at(0.0);
        let approach = at(params.approach_distance);
        PickMotion {
            above: Pose::from_parts(
                approach.translation,
                tool_rotation_facing(&Vector3::z(), yaw),
            ),
            approach,
            descend_to: at(-params.overtravel),
            contact,
            lift: Translation3::new(0.0, 0.0, params.lift_height) * contact,
        }
    }

    /// The lift from where the descent really stopped.
    pub fn lift_from(&self, actual: &Pose) -> Pose {
        let height = self.lift.translation.vector.z - self.contact.translation.vector.z;
        Translation3::new(0.0, 0.0, height) * actual
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tightpack_workcell::nalgebra::Point3;

    fn pick(normal: Vector3<f64>) -> PickPoint {
        PickPoint {
            position: Point3::new(0.5, -0.2, 0.05),
            normal,
            flat_radius: 0.02,
            score: 1.0,
        }
    }

    #[test]
    fn a_top_face_pick_is_top_down() {
        let m = PickMotion::new(&pick(Vector3::z()), 0.3, &PickParams::default());
        assert!((m.approach.translation.vector - Vector3::new(0.5, -0.2, 0.11)).norm() < 1e-12);
        assert!((m.descend_to.translation.vector - Vector3::new(0.5, -0.2, 0.035)).norm() < 1e-12);
        assert!((m.lift.translation.vector - Vector3::new(0.5, -0.2, 0.17)).norm() < 1e-12);
        let z = m.contact.rotation * Vector3::z();
        assert!((z + Vector3::z()).norm() < 1e-12);
        let x = m.contact.rotation * Vector3::x();
        assert!((x - Vector3::new(0.3f64.cos(), 0.3f64.sin(), 0.0)).norm() < 1e-12);
    }

    #[test]
    fn a_tilted_face_is_approached_along_its_normal() {
        let n = Vector3::new(0.0, 0.2, 1.0).normalize();
        let m = PickMotion::new(&pick(n), 0.0, &PickParams::default());
        let travel = m.descend_to.translation.vector - m.approach.translation.vector;
        assert!((travel.normalize() + n).norm() < 1e-12);
        assert!((m.contact.rotation * Vector3::z() + n).norm() < 1e-12);
    }
}
