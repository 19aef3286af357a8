//! tightpack plugin `picking`: pick, transfer and release with the compliant suction cup, and
//! the paper's V5 baseline (a pose-unaware pick at a locally graspable point, a drop above the
//! target centre with no orientation adjustment).
//!
//! - [`PickMotion`]: approach, guarded descent along the face normal, lift; the cup square to
//!   the face or, where the arm cannot take it there, tilted within the seal's tolerance
//!   ([`approach_axes`], the workcell's `ToolTube`).
//! - [`release_tool_pose`]: the tool pose that puts the held object (with its offset under the
//!   cup) at a target.
//! - [`pick_steps`], [`planned_pick_steps`], [`transfer_steps`], [`release_steps`],
//!   [`drop_steps`]: the arm and suction steps the nodes run (a `MotionSequence` of
//!   `tightpack-workcell`).
//! - [`locally_graspable_point`] and [`drop_above_pose`]: the V5 baseline.
//!
//! - [`choose_pick_motion`]: which pick motion the arm runs (square, tilted, or by a side face);
//!   [`next_target`]: the next target of `Â_goal` from what the target bin shows;
//!   [`home_steps`]: the way home, out of the cameras' view;
//!   [`check_release_in_place`]: whether the held object may be let go where the arm is.
//!
//! Its nodes ([`nodes`]: `Pick`, `Transfer`, `Release`, `DropAbove`, `ReleaseInPlace`,
//! `LocallyGraspablePoint`, `NextTarget`, `MoveHome`) are registered by [`register`]. Each is a thin wrapper: it reads its
//! ports, calls the functions above and runs their steps on the tree's `Workcell` (the motions
//! as `MotionAction`s of the workcell crate), counting picks, failed picks and transfers; a
//! failure leaves its kind on the `reason` port.
#![deny(missing_docs)]

mod approach_axis;
mod drop_above;
mod graspable_point;
mod home_steps;
pub mod nodes;
mod pick_choice;
mod pick_motion;
mod pick_steps;
mod place_steps;
mod release_in_place;
mod release_pose;
mod target_choice;
#[cfg(test)]
mod test_models;
mod transit_planner;

pub use approach_axis::{
    approach_axes, lip_room_along, side_face_pick_points, workable_pick_motion,
};
pub use drop_above::drop_above_pose;
pub use graspable_point::{GraspableParams, locally_graspable_point};
pub use home_steps::{AT_HOME, home_steps, is_at_home};
pub use pick_choice::{PickRequest, choose_pick_motion, highest_rim, object_yaw, yaw_of};
pub use pick_motion::{PickMotion, PickParams, tool_rotation_facing};
pub use pick_steps::{StepSpeeds, over_pick_pose, pick_steps, planned_pick_steps};
pub use place_steps::{drop_steps, release_steps, retreat_step, transfer_steps};
pub use release_in_place::{InPlaceRefusal, check_release_in_place, release_in_place_steps};
pub use release_pose::release_tool_pose;
pub use target_choice::{BinView, next_target, target_after};
pub use transit_planner::TransitPlanner;

use tightpack_bt::Registry;
use tightpack_workcell::motion_sequence::MotionAction;

/// Registers this plugin's node types: `Pick`, `Transfer`, `Release`, `DropAbove`,
/// `ReleaseInPlace`, `NextTarget`, `LocallyGraspablePoint`, `MoveHome`.
pub fn register(registry: &mut Registry) {
    registry.register_stateful_action::<MotionAction<nodes::Pick>>();
    registry.register_stateful_action::<MotionAction<nodes::Transfer>>();
    registry.register_stateful_action::<MotionAction<nodes::Release>>();
    registry.register_stateful_action::<MotionAction<nodes::DropAbove>>();
    registry.register_stateful_action::<MotionAction<nodes::ReleaseInPlace>>();
    registry.register_sync_action::<nodes::NextTarget>();
    registry.register_sync_action::<nodes::LocallyGraspablePoint>();
    registry.register_stateful_action::<MotionAction<nodes::MoveHome>>();
}
