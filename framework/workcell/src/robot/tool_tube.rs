//! The tube behind the suction cup, and whether it keeps clear of the walls.
//!
//! [`ArmLineCheck`](super::ArmLineCheck) leaves the tool body out: it is compliant and meets
//! objects as a body in the physics world. Against a bin wall, though, a tube that lands on the
//! wall's top edge keeps the cup off a face (a pick), or wedges it against the wall so that the
//! arm's protective stop trips (a tilted tool in a topple). Primitives that choose between
//! tool poses ask [`ToolTube::is_clear_of`] before they commit.

use nalgebra::Point3;

use super::{CollisionGeometry, Obstacle, RobotModel, TOOL_BODY_LINK, WorkcellObstacles};
use crate::Pose;

/// Spacing of the points checked along the tube's axis, metres.
const TUBE_SAMPLE_SPACING: f64 = 0.005;
/// How far the tube must keep from a wall, metres: the physics engine's contacts begin 2 mm
/// before the surfaces touch, and the cup gives a little sideways on its spring.
pub const TUBE_MARGIN: f64 = 0.002;

/// The tube behind the cup, as the robot model's collision cylinder of the tool body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolTube {
    /// The tube's radius, metres.
    pub radius: f64,
    /// Its axis, in the tool frame (z out of the cup, origin at the lip): from the end nearest
    /// the lip to the far end.
    pub axis: [Point3<f64>; 2],
}

impl ToolTube {
    /// The longest cylinder of the tool body link ([`TOOL_BODY_LINK`]) of `robot`, in the tool
    /// frame; `None` when the model has no such link or cylinder.
    pub fn of_robot(robot: &RobotModel) -> Option<ToolTube> {
        let link = robot.link_index(TOOL_BODY_LINK).ok()?;
        let home = vec![0.0; robot.dof()];
        let poses = robot.link_poses(&home).ok()?;
        let base_from_tool = poses.last()?;
        let tool_from_link = base_from_tool.inverse() * poses.get(link)?;
        robot
            .collision_shapes()
            .iter()
            .filter(|s| s.link == link)
            .filter_map(|s| match s.geometry {
                CollisionGeometry::Cylinder {
                    radius,
                    half_length,
                } => {
                    let shape = tool_from_link * s.link_from_shape;
                    let ends =
                        [-half_length, half_length].map(|z| shape * Point3::new(0.0, 0.0, z));
                    Some((half_length, radius, ends))
                }
                _ => None,
            })
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, radius, mut axis)| {
                // Nearest the lip first: the lip is the origin, the tube behind it (z < 0).
                if axis[0].z < axis[1].z {
                    axis.swap(0, 1);
                }
                ToolTube { radius, axis }
            })
    }

    /// The first box of `obstacles` that the tube, with the tool at `base_from_tool`, comes
    /// nearer than its radius and [`TUBE_MARGIN`] (its name), or `None` when it clears them all.
    pub fn first_obstacle_met<'a>(
        &self,
        base_from_tool: &Pose,
        obstacles: &'a WorkcellObstacles,
    ) -> Option<&'a str> {
        let boxes = obstacles.obstacles();
        (0..boxes.len())
            .find(|&k| !self.is_clear_of(base_from_tool, &boxes[k..=k]))
            .map(|k| obstacles.name(k).unwrap_or("an obstacle"))
    }

    /// `true` when the tube, with the tool at `base_from_tool`, keeps its radius and
    /// [`TUBE_MARGIN`] from every box of `obstacles` (checked every 5 mm along its axis).
    pub fn is_clear_of(&self, base_from_tool: &Pose, obstacles: &[Obstacle]) -> bool {
        let [near, far] = self.axis.map(|p| base_from_tool * p);
        let length = (far - near).norm();
        let samples = (length / TUBE_SAMPLE_SPACING).ceil().max(1.0) as usize;
        (0..=samples).all(|k| {
            let point = near + (far - near) * (k as f64 / samples as f64);
            obstacles
                .iter()
                .all(|o| o.distance_to_point(&point) > self.radius + TUBE_MARGIN)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iiwa() -> RobotModel {
        RobotModel::iiwa14().expect("the compiled-in URDF")
    }

    #[test]
    fn the_tube_is_the_tool_bodys_cylinder_behind_the_lip() {
        let tube = ToolTube::of_robot(&iiwa()).expect("the iiwa's tool has a tube");
        assert!((tube.radius - 0.02).abs() < 1e-12);
        // 15 mm to 135 mm behind the lip (the URDF: a 120 mm tube ending 15 mm above the lip).
        assert!((tube.axis[0] - Point3::new(0.0, 0.0, -0.015)).norm() < 1e-9);
        assert!((tube.axis[1] - Point3::new(0.0, 0.0, -0.135)).norm() < 1e-9);
    }
}
