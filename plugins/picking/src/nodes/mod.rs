//! The picking plugin's behavior-tree nodes: `Pick`, `Transfer`, `Release`, `ReleaseInPlace`,
//! `DropAbove` and
//! `LocallyGraspablePoint` (the V5 baseline), `NextTarget`, and `MoveHome` (out of the
//! cameras' view before sensing). The motions are `MotionPrimitive`s, registered as
//! `MotionAction<Pick>` and so on.

mod drop_above;
mod locally_graspable_point;
mod move_home;
mod next_target;
mod pick;
mod release;
mod release_in_place;
mod transfer;

pub use drop_above::DropAbove;
pub use locally_graspable_point::LocallyGraspablePoint;
pub use move_home::MoveHome;
pub use next_target::NextTarget;
pub use pick::Pick;
pub use release::Release;
pub use release_in_place::ReleaseInPlace;
pub use transfer::Transfer;
