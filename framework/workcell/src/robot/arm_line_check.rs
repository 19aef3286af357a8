//! The arm's fixed surroundings and the check of a straight tool line against them.
//!
//! [`WorkcellObstacles`] are the boxes the arm's links must not touch: every bin (floor and
//! four walls) and the table top, each with a name for messages. [`ArmLineCheck`] plans a tool
//! line through waypoints with the robot model (reach, joint limits, singularities, no branch
//! jump) and checks every sample against those obstacles: the simulated arm refuses a
//! commanded line with this check, and a primitive that can choose between several motions
//! (the toppling directions) runs it first, so that it commits to one the arm will execute.
//!
//! The tool body (the tube and cup, [`TOOL_BODY_LINK`]) is left out: it is compliant and meets
//! objects and walls as a body in the physics world, as on the robot.

use std::sync::Arc;

use nalgebra::Translation3;

use super::{
    ArmCollisionChecker, CartesianPath, CartesianPathOptions, CollisionOptions, Contact,
    LinkCollision, Obstacle, PathError, RobotModel,
};
use crate::Pose;
use crate::scene::{BinWall, Scene, table_box};

/// The URDF link of the tool body (tube and cup), left out of the arm's collision check.
pub const TOOL_BODY_LINK: &str = "suction_tool";
/// How far below the table top its obstacle box sits, metres (the base link stands on it and
/// must not count as touching it).
pub const TABLE_CLEARANCE: f64 = 0.001;

/// The boxes around the arm, each with what it is (`wall +x of bin \`source\``, `the table`).
#[derive(Debug, Clone)]
pub struct WorkcellObstacles {
    obstacles: Vec<Obstacle>,
    names: Vec<String>,
}

impl WorkcellObstacles {
    /// The bins of `scene` (floor, then the walls in [`BinWall::ALL`] order) and its table.
    pub fn of_scene(scene: &Scene) -> WorkcellObstacles {
        let mut out = WorkcellObstacles::of_bins(scene);
        let (table, half) = table_box(scene);
        out.obstacles.push(Obstacle::new(
            table * Translation3::new(0.0, 0.0, -TABLE_CLEARANCE),
            half,
        ));
        out.names.push("the table".to_string());
        out
    }

    /// The bins of `scene` only.
    pub fn of_bins(scene: &Scene) -> WorkcellObstacles {
        let mut obstacles = Vec::new();
        let mut names = Vec::new();
        for bin in &scene.bins {
            let parts = std::iter::once("the floor".to_string()).chain(
                BinWall::ALL
                    .iter()
                    .map(|w| format!("wall {}", wall_name(*w))),
            );
            for ((pose, half), part) in bin.boxes().into_iter().zip(parts) {
                obstacles.push(Obstacle::new(pose, half));
                names.push(format!("{part} of bin `{}`", bin.name));
            }
        }
        WorkcellObstacles { obstacles, names }
    }

    /// The boxes, in the order [`Contact::Obstacle`] indexes them.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// What box `index` of [`WorkcellObstacles::obstacles`] is (`wall -y of bin \`source\``).
    pub fn name(&self, index: usize) -> Option<&str> {
        self.names.get(index).map(String::as_str)
    }

    /// A collision in words: `link \`iiwa_link_7\` hits the table`.
    pub fn describe(&self, collision: &LinkCollision) -> String {
        let what = match &collision.with {
            Contact::Obstacle(index) => self
                .names
                .get(*index)
                .cloned()
                .unwrap_or_else(|| format!("obstacle {index}")),
            Contact::Link(other) => format!("link `{other}`"),
        };
        format!("link `{}` hits {what}", collision.link)
    }
}

/// A wall's name as files write faces: `+x`, `-x`, `+y`, `-y`.
fn wall_name(wall: BinWall) -> &'static str {
    match wall {
        BinWall::PosX => "+x",
        BinWall::NegX => "-x",
        BinWall::PosY => "+y",
        BinWall::NegY => "-y",
    }
}

/// Plans straight tool lines with the robot model and checks them against the workcell.
pub struct ArmLineCheck {
    robot: Arc<RobotModel>,
    checker: ArmCollisionChecker,
    obstacles: WorkcellObstacles,
    collision: CollisionOptions,
}

impl ArmLineCheck {
    /// A check for `robot` among `obstacles`, the tool body left out.
    pub fn new(robot: Arc<RobotModel>, obstacles: WorkcellObstacles) -> ArmLineCheck {
        ArmLineCheck {
            checker: ArmCollisionChecker::new(&robot),
            robot,
            obstacles,
            collision: CollisionOptions::with_margin(0.0).excluding(&[TOOL_BODY_LINK]),
        }
    }

    /// The robot model.
    pub fn robot(&self) -> &RobotModel {
        &self.robot
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &WorkcellObstacles {
        &self.obstacles
    }

    /// The link collision checker (for checks of single configurations).
    pub fn checker(&self) -> &ArmCollisionChecker {
        &self.checker
    }

    /// The collision options of every check (no margin, the tool body left out).
    pub fn collision_options(&self) -> &CollisionOptions {
        &self.collision
    }

    /// One straight tool line from the configuration `start` to `goal`, planned with
    /// `options` and clear of the obstacles; the error says why not (`link \`iiwa_link_7\`
    /// hits wall -x of bin \`source\` at 75% of the segment`).
    pub fn segment(
        &self,
        start: &[f64],
        goal: &Pose,
        options: &CartesianPathOptions,
    ) -> Result<CartesianPath, String> {
        let path = self
            .robot
            .cartesian_path(start, goal, options)
            .map_err(|e| e.to_string())?;
        path.check_collisions(&self.checker, self.obstacles.obstacles(), &self.collision)
            .map_err(|e| match &e {
                PathError::Collision { at, collision } => format!(
                    "{} at {:.0}% of the segment",
                    self.obstacles.describe(collision),
                    at * 100.0
                ),
                other => other.to_string(),
            })?;
        Ok(path)
    }

    /// The tool line from `start` through every waypoint in turn, planned slowly (the arm's
    /// own timing decides its speed); the joints at the end, or which segment fails and why.
    pub fn line_through(&self, start: &[f64], waypoints: &[Pose]) -> Result<Vec<f64>, String> {
        let options = CartesianPathOptions {
            tool_speed: PLANNING_SPEED,
            tool_angular_speed: PLANNING_SPEED,
            ..CartesianPathOptions::default()
        };
        let mut joints = start.to_vec();
        for (k, waypoint) in waypoints.iter().enumerate() {
            let path = self
                .segment(&joints, waypoint, &options)
                .map_err(|e| format!("segment to waypoint {k}: {e}"))?;
            if let Some(last) = path.joints.last() {
                joints = last.clone();
            }
        }
        Ok(joints)
    }
}

/// Tool speed (m/s and rad/s) at which lines are planned, so that the robot model's
/// joint-velocity check never refuses them: the arm times the motion itself.
pub const PLANNING_SPEED: f64 = 1e-3;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{IkOptions, IkTarget};
    use nalgebra::Point3;

    fn check() -> (ArmLineCheck, Scene) {
        let scene = Scene::default_embedded();
        let robot = Arc::new(RobotModel::iiwa14().expect("the compiled-in URDF"));
        (
            ArmLineCheck::new(robot, WorkcellObstacles::of_scene(&scene)),
            scene,
        )
    }

    /// A line down into the middle of the source bin passes; the same line through its floor
    /// is refused, naming the floor of that bin.
    #[test]
    fn a_line_into_the_bin_passes_and_one_through_its_floor_names_the_floor() {
        let (check, scene) = check();
        let bin = scene.bin(&scene.source_bin).expect("a source bin");
        let down = |z: f64| {
            crate::pose::top_down_pose((bin.base_from_bin * Point3::new(0.0, 0.0, z)).coords, 0.0)
        };
        let start = check
            .robot()
            .solve_ik(
                &IkTarget::Pose(down(0.2)),
                &scene.robot.home,
                &IkOptions::default(),
            )
            .expect("above the source bin is reachable")
            .joints;
        assert!(check.line_through(&start, &[down(0.06)]).is_ok());
        // The cup 17 cm under the floor puts the flange (13.5 cm above the lip) into it.
        let err = check
            .line_through(&start, &[down(0.06), down(-0.17)])
            .expect_err("through the floor");
        assert!(
            err.starts_with(
                "segment to waypoint 1: link `iiwa_link_7` hits the floor of bin `source` at "
            ),
            "{err}"
        );
    }

    #[test]
    fn every_bin_part_and_the_table_have_a_name() {
        let (check, scene) = check();
        assert_eq!(
            check.obstacles().obstacles().len(),
            5 * scene.bins.len() + 1
        );
        let names = &check.obstacles().names;
        assert_eq!(names[0], "the floor of bin `source`");
        assert_eq!(names.last().map(String::as_str), Some("the table"));
    }
}
