//! [`SimWorld`]: the simulated workcell's physics (rapier3d).
//!
//! The world holds the table, the bins with their compliant walls, the objects, and the tool
//! (a kinematic flange driven along the arm's paths, a compliant cup, the suction spring). One
//! [`SimWorld::step`] advances everything by the scene's fixed timestep: the flange moves along
//! its trajectory, the cup seals if the vacuum is on and it sits on a good face, physics steps,
//! the seal breaks if pulled too hard, a guarded move ends on contact. rapier is built without
//! its `parallel` feature and everything is inserted in a fixed order, so the same scene and
//! seed give the same poses bit for bit.
//!
//! The arm and suction commands live in `sim_world_tool.rs`, the scene checks in
//! `scene_validation.rs`.

use std::sync::Arc;

use nalgebra::Vector3;
use rapier3d::prelude::{ColliderBuilder, IntegrationParameters, PhysicsWorld, RigidBodyBuilder};
use tightpack_workcell::hardware::{MotionStatus, TrueObject};
use tightpack_workcell::robot::RobotModel;
use tightpack_workcell::scene::{BinWall, Scene};
use tightpack_workcell::{CuboidModel, Pose};

use crate::collision_groups::{object_groups, static_groups};
use crate::compliant_bin::{CompliantBin, wall_pose};
use crate::compliant_tool::{CompliantTool, ToolCompliance, body_pose};
use crate::glam_conversion::{from_rapier_vector, to_rapier_pose, to_rapier_vector};
use crate::path_validation::PathValidator;
use crate::random_pile::{PileOptions, throw_pile};
use crate::rng_stream::{RngStream, stream_rng};
use crate::scene_validation::validate_scene;
use crate::sim_error::SimError;
use crate::sim_object::SimObject;
use crate::suction_cup::SuctionCup;
use crate::tool_motion::ToolMotion;
use tightpack_workcell::scene::table_box;

/// rapier's length unit: the size of a typical object, metres. rapier scales its contact slop
/// (0.5 % of it) and prediction distance (2 %) by it; at the default of 1 m a soap bar could
/// sink 5 mm into the floor.
const LENGTH_UNIT: f64 = 0.1;
/// Gauss-Seidel sweeps per substep. The suction spring hangs the object from the light cup,
/// which hangs from the flange on its own spring; with rapier's default single sweep that chain
/// settles 6 % short of Hooke's law (a held bar sags 1.68 mm instead of `m·g/k` = 1.80 mm),
/// with two it is within 0.5 %.
const PGS_ITERATIONS: usize = 2;

/// The simulated workcell's physics world.
pub struct SimWorld {
    pub(crate) scene: Arc<Scene>,
    pub(crate) seed: u64,
    pub(crate) physics: PhysicsWorld,
    pub(crate) bins: Vec<CompliantBin>,
    pub(crate) objects: Vec<SimObject>,
    pub(crate) tool: CompliantTool,
    pub(crate) motion: ToolMotion,
    pub(crate) suction: SuctionCup,
    pub(crate) robot: Arc<RobotModel>,
    pub(crate) paths: PathValidator,
    steps: u64,
}

impl SimWorld {
    /// The scene's workcell with a random pile of its objects settled in the source bin
    /// ([`crate::random_pile`]), drawn from `seed`; world time starts at zero after settling.
    pub fn new(scene: Arc<Scene>, seed: u64) -> Result<SimWorld, SimError> {
        SimWorld::empty(scene, seed)?.with_pile(&PileOptions::default())
    }

    /// Throws the scene's objects into this (empty) world's source bin and lets them settle.
    pub fn with_pile(self, options: &PileOptions) -> Result<SimWorld, SimError> {
        let mut rng = stream_rng(self.seed, RngStream::Pile, 0);
        let mut world = throw_pile(self, &mut rng, options)?;
        world.reset_time();
        Ok(world)
    }

    /// A world with the scene's table, bins and arm (at its home configuration) and no objects.
    ///
    /// The robot model is read from the scene's URDF (the embedded copy for an `assets/…` path
    /// not on disk); its tool link must be the scene's.
    pub fn empty(scene: Arc<Scene>, seed: u64) -> Result<SimWorld, SimError> {
        validate_scene(&scene)?;
        let urdf = scene
            .robot
            .urdf_text()
            .map_err(|e| SimError::RobotModel(e.to_string()))?;
        let robot =
            RobotModel::from_urdf_str(&urdf).map_err(|e| SimError::RobotModel(e.to_string()))?;
        SimWorld::with_robot(scene, seed, Arc::new(robot))
    }

    /// Like [`SimWorld::empty`], with a robot model already loaded.
    pub fn with_robot(
        scene: Arc<Scene>,
        seed: u64,
        robot: Arc<RobotModel>,
    ) -> Result<SimWorld, SimError> {
        validate_scene(&scene)?;
        if robot.tool_link() != scene.robot.tool_link {
            return Err(SimError::RobotModel(format!(
                "the scene's tool link is `{}` but the URDF's chain ends at `{}`",
                scene.robot.tool_link,
                robot.tool_link()
            )));
        }
        let home_tool = robot
            .base_from_tool(&scene.robot.home)
            .map_err(|e| SimError::RobotModel(format!("the scene's home configuration: {e}")))?;
        let mut physics = PhysicsWorld::new();
        physics.gravity = to_rapier_vector(&scene.physics.gravity);
        physics.integration_parameters = IntegrationParameters {
            dt: scene.physics.timestep as f32,
            length_unit: LENGTH_UNIT as f32,
            num_internal_pgs_iterations: PGS_ITERATIONS,
            ..IntegrationParameters::default()
        };
        insert_table(&mut physics, &scene);
        let bins = scene
            .bins
            .iter()
            .map(|b| CompliantBin::build(&mut physics, b, scene.physics.bin_friction))
            .collect();
        let tool = CompliantTool::build(
            &mut physics,
            &home_tool,
            scene.suction.cup_radius,
            ToolCompliance::default(),
        );
        let suction = SuctionCup {
            spec: scene.suction,
            vacuum: false,
            attachment: None,
            last_seal_failure: None,
            last_release: None,
            armed: true,
            drop_rate: scene.faults.suction_drop_rate,
            fault_rng: stream_rng(seed, RngStream::SuctionFaults, 0),
        };
        Ok(SimWorld {
            paths: PathValidator::new(robot.clone(), &scene),
            motion: ToolMotion::at_rest(home_tool, scene.robot.home.clone()),
            scene,
            seed,
            physics,
            bins,
            objects: Vec::new(),
            tool,
            suction,
            robot,
            steps: 0,
        })
    }

    /// Adds an object of `model` at `base_from_object`, at rest; returns its index.
    pub fn add_object(&mut self, model: &CuboidModel, base_from_object: &Pose) -> usize {
        let h = model.half_extents();
        // No continuous collision detection: it nearly doubles the cost of a settling pile
        // (32 → 18 ms per simulated second of nine falling bars), and nothing here moves fast
        // enough to tunnel. A bar thrown into the pile falls at most ~0.15 m (1.7 m/s, 7 mm a
        // step at 240 Hz) onto a floor backed by the 5 cm table, and the arm pushes at
        // 0.15 m/s (0.6 mm a step) against 5 mm walls.
        let (body, _) = self.physics.insert(
            RigidBodyBuilder::dynamic().pose(to_rapier_pose(base_from_object)),
            ColliderBuilder::cuboid(h.x as f32, h.y as f32, h.z as f32)
                .mass(model.mass as f32)
                .friction(model.friction as f32)
                .restitution(0.05)
                .collision_groups(object_groups()),
        );
        self.objects.push(SimObject {
            model: model.clone(),
            body,
        });
        self.objects.len() - 1
    }

    /// Removes the last object added (a pile draw that landed outside the bin).
    pub(crate) fn remove_last_object(&mut self) {
        if let Some(object) = self.objects.pop() {
            self.physics.remove_body(object.body);
        }
    }

    /// Advances the world by one timestep.
    pub fn step(&mut self) {
        let dt = self.timestep();
        let flange = self.motion.advance(dt);
        self.tool.drive_flange(&mut self.physics, &flange);
        if self.suction.vacuum && self.suction.attachment.is_none() {
            self.suction
                .try_seal(&mut self.physics, self.tool.cup, &self.objects);
        }
        self.physics.step();
        let transferring = self.motion.is_moving();
        self.suction.after_step(
            &mut self.physics,
            self.tool.cup,
            &self.objects,
            transferring,
            dt,
        );
        let deflection = self.tool.deflection(&self.physics).norm();
        self.motion.check_contact(
            self.tool.external_force(&self.physics),
            deflection,
            self.tool.compliance.max_deflection,
        );
        self.steps += 1;
    }

    /// Steps until `seconds` more of world time have passed (rounded to whole steps).
    pub fn step_for(&mut self, seconds: f64) {
        let n = (seconds / self.timestep()).round().max(0.0) as u64;
        for _ in 0..n {
            self.step();
        }
    }

    /// Steps until the current motion ends or `timeout` seconds pass; returns its status.
    pub fn run_motion(&mut self, timeout: f64) -> MotionStatus {
        let end = self.time() + timeout;
        while self.motion.is_moving() && self.time() < end {
            self.step();
        }
        self.motion.status()
    }

    /// The physics timestep, seconds.
    pub fn timestep(&self) -> f64 {
        self.scene.physics.timestep
    }

    /// World time since the world was built (for a world with a pile: since it settled), seconds.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.timestep()
    }

    /// Physics steps taken since time zero.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Starts the clock again at zero (after drawing the initial pile).
    pub(crate) fn reset_time(&mut self) {
        self.steps = 0;
    }

    /// The scene the world was built from.
    pub fn scene(&self) -> &Arc<Scene> {
        &self.scene
    }

    /// The episode seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The robot model that validates the arm's motions.
    pub fn robot(&self) -> &Arc<RobotModel> {
        &self.robot
    }

    /// Number of objects.
    pub fn object_count(&self) -> usize {
        self.objects.len()
    }

    /// True object poses `base_from_object`, by index.
    pub fn object_poses(&self) -> Vec<Pose> {
        self.objects
            .iter()
            .map(|o| body_pose(&self.physics, o.body))
            .collect()
    }

    /// Object models, by index (aligned with [`SimWorld::object_poses`]).
    pub fn object_models(&self) -> Vec<&CuboidModel> {
        self.objects.iter().map(|o| &o.model).collect()
    }

    /// Every object with its true pose.
    pub fn objects(&self) -> Vec<TrueObject> {
        self.objects
            .iter()
            .enumerate()
            .map(|(index, o)| TrueObject {
                index,
                model: o.model.name.clone(),
                base_from_object: body_pose(&self.physics, o.body),
            })
            .collect()
    }

    /// Linear and angular speed of object `index` (m/s, rad/s).
    pub fn object_speed(&self, index: usize) -> Option<(f64, f64)> {
        let body = self.physics.bodies.get(self.objects.get(index)?.body)?;
        Some((
            from_rapier_vector(body.linvel()).norm(),
            from_rapier_vector(body.angvel()).norm(),
        ))
    }

    /// `true` when every object moves slower than `linear` m/s and `angular` rad/s.
    pub fn is_at_rest(&self, linear: f64, angular: f64) -> bool {
        (0..self.objects.len()).all(|i| {
            self.object_speed(i)
                .is_none_or(|(v, w)| v <= linear && w <= angular)
        })
    }

    /// Teleports object `index` to `base_from_object`, at rest (test set-ups).
    pub fn set_object_pose(&mut self, index: usize, base_from_object: &Pose) {
        let Some(object) = self.objects.get(index) else {
            return;
        };
        if let Some(body) = self.physics.bodies.get_mut(object.body) {
            body.set_position(to_rapier_pose(base_from_object), true);
            body.set_linvel(to_rapier_vector(&Vector3::zeros()), true);
            body.set_angvel(to_rapier_vector(&Vector3::zeros()), true);
        }
    }

    /// The bins' floors and walls as boxes `(base_from_box, half_extents)`, walls where their
    /// springs hold them now; per bin the floor first, then the walls in [`BinWall::ALL`] order.
    pub fn bin_boxes(&self) -> Vec<(Pose, Vector3<f64>)> {
        let mut boxes = Vec::with_capacity(self.bins.len() * 5);
        for bin in &self.bins {
            boxes.push((body_pose(&self.physics, bin.floor), bin.floor_half_extents));
            for wall in &bin.walls {
                boxes.push((wall_pose(&self.physics, wall), wall.half_extents));
            }
        }
        boxes
    }

    /// How far the top edge of `wall` of bin `bin` has moved outwards from rest, metres.
    pub fn wall_deflection(&self, bin: &str, wall: BinWall) -> Option<f64> {
        let bin = self.bins.iter().find(|b| b.bin.name == bin)?;
        Some(bin.deflection(&self.physics, wall))
    }
}

/// The table: a fixed slab whose top is at the scene's table height, under every bin.
fn insert_table(physics: &mut PhysicsWorld, scene: &Scene) {
    let (pose, half) = table_box(scene);
    physics.insert(
        RigidBodyBuilder::fixed().pose(to_rapier_pose(&pose)),
        ColliderBuilder::cuboid(half.x as f32, half.y as f32, half.z as f32)
            .friction(scene.physics.bin_friction as f32)
            .collision_groups(static_groups()),
    );
}
