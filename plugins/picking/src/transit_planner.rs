//! The transit between the bins with the object held: a joint-space motion planned once by
//! RRT-Connect around the bins and replayed from a [`TransitCache`] (the paper precomputed its
//! transit with RRT* and replayed it; a straight Cartesian line across the workcell drags a
//! redundant arm into its joint limits).

use std::sync::{Arc, Mutex};

use tightpack_workcell::Pose;
use tightpack_workcell::robot::{
    ArmCollisionChecker, CartesianPathOptions, IkOptions, IkTarget, Obstacle, RobotModel,
    TransitCache, TransitOptions, WorkcellObstacles,
};
use tightpack_workcell::scene::Scene;

/// Plans (or replays) transit motions for one workcell.
#[derive(Clone)]
pub struct TransitPlanner {
    robot: Arc<RobotModel>,
    checker: Arc<ArmCollisionChecker>,
    obstacles: Vec<Obstacle>,
    cache: Arc<Mutex<TransitCache>>,
    options: TransitOptions,
}

impl TransitPlanner {
    /// A planner around the bins of `scene` for `robot`, with an empty cache.
    pub fn new(robot: Arc<RobotModel>, scene: &Scene) -> TransitPlanner {
        let obstacles = WorkcellObstacles::of_bins(scene).obstacles().to_vec();
        TransitPlanner {
            checker: Arc::new(ArmCollisionChecker::new(&robot)),
            robot,
            obstacles,
            cache: Arc::new(Mutex::new(TransitCache::new())),
            options: TransitOptions::default(),
        }
    }

    /// Whether the straight tool line from the configuration `start` to `goal` passes the
    /// robot model's checks (reach, singularities, joint continuity; not obstacles), as the
    /// arm would check it before moving.
    pub fn cartesian_line_ok(&self, start: &[f64], goal: &Pose) -> bool {
        let options = CartesianPathOptions {
            // Planned slowly, as the arm plans: the velocity check is the arm's timing.
            tool_speed: 0.01,
            tool_angular_speed: 0.01,
            ..CartesianPathOptions::default()
        };
        self.robot.cartesian_path(start, goal, &options).is_ok()
    }

    /// The boxes the planner keeps the arm clear of: every bin's floor and walls.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Whether some joint configuration puts the tool at `goal` (the IK [`joint_path`] solves
    /// first, near `start`).
    ///
    /// [`joint_path`]: TransitPlanner::joint_path
    pub fn reaches(&self, start: &[f64], goal: &Pose) -> bool {
        self.goal_joints(start, goal).is_ok()
    }

    fn goal_joints(&self, start: &[f64], goal: &Pose) -> Result<Vec<f64>, String> {
        let ik = IkOptions {
            preferred_posture: Some(start.to_vec()),
            ..IkOptions::default()
        };
        self.robot
            .solve_ik(&IkTarget::Pose(*goal), start, &ik)
            .map(|s| s.joints)
            .map_err(|e| format!("transit goal: {e}"))
    }

    /// The joint path (after `start`) that brings the tool to `goal`: IK near `start`, then a
    /// collision-free transit, replayed when the same request was planned before.
    pub fn joint_path(&self, start: &[f64], goal: &Pose) -> Result<Vec<Vec<f64>>, String> {
        let goal_joints = self.goal_joints(start, goal)?;
        self.joint_path_to(start, &goal_joints)
    }

    /// The joint path (after `start`) to the configuration `goal`: a collision-free transit,
    /// replayed when the same request was planned before.
    pub fn joint_path_to(&self, start: &[f64], goal: &[f64]) -> Result<Vec<Vec<f64>>, String> {
        let mut cache = self
            .cache
            .lock()
            .map_err(|_| "the transit cache is poisoned".to_string())?;
        let (path, _replayed) = cache
            .plan_or_replay(&self.checker, &self.obstacles, start, goal, &self.options)
            .map_err(|e| format!("transit: {e}"))?;
        Ok(path.waypoints.into_iter().skip(1).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tightpack_workcell::nalgebra::Vector3;
    use tightpack_workcell::robot::CartesianPathOptions;

    /// `MoveHome`'s motion: after a failed pick the tool hangs low over the source bin, in the
    /// camera's view; straight up above the rim and the planned joint path from there end at
    /// the home configuration.
    #[test]
    fn home_is_reached_from_low_over_the_source_bin() {
        let scene = Scene::default_embedded();
        let robot = Arc::new(RobotModel::iiwa14().expect("the compiled-in URDF"));
        let planner = TransitPlanner::new(robot.clone(), &scene);
        let bin = scene.bin(&scene.source_bin).expect("a source bin");
        let home = scene.robot.home.clone();
        let rim = bin.base_from_bin.translation.vector.z + bin.inner_size.z;
        let low = tightpack_workcell::pose::top_down_pose(
            bin.floor_centre().coords + Vector3::new(0.05, -0.04, 0.07),
            0.4,
        );
        let start = robot
            .solve_ik(&IkTarget::Pose(low), &home, &IkOptions::default())
            .expect("low over the pile is reachable")
            .joints;
        let mut up = low;
        up.translation.vector.z = rim + 0.06;
        let line = robot
            .cartesian_path(&start, &up, &CartesianPathOptions::default())
            .expect("straight up out of the bin");
        let cleared = line.trajectory().waypoints.last().expect("a path").clone();
        let path = planner
            .joint_path_to(&cleared, &home)
            .unwrap_or_else(|e| panic!("no path home: {e}"));
        let end = path.last().expect("a non-empty path");
        assert!(end.iter().zip(&home).all(|(q, h)| (q - h).abs() < 1e-9));
        // Collision-free against the bins all the way (the planner's own check, re-run here).
        let checker = ArmCollisionChecker::new(&robot);
        for q in &path {
            assert!(
                checker
                    .is_clear(q, &planner.obstacles, &planner.options.collision)
                    .expect("7 joints")
            );
        }
    }
}
