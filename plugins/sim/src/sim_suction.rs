//! The simulated vacuum cup: [`Suction`] over a shared [`crate::SimWorld`].

use tightpack_workcell::hardware::{Suction, SuctionError};

use crate::sim_arm::{SharedWorld, lock_world};

/// The simulated suction cup: seals only on a flat enough patch of a face, holds the object on
/// the scene's spring, lets go when switched off or pulled too hard.
#[derive(Clone)]
pub struct SimSuction {
    world: SharedWorld,
}

impl SimSuction {
    /// The cup of `world`.
    pub fn new(world: SharedWorld) -> SimSuction {
        SimSuction { world }
    }
}

impl Suction for SimSuction {
    fn set_vacuum(&mut self, on: bool) -> Result<(), SuctionError> {
        lock_world(&self.world).set_vacuum(on);
        Ok(())
    }

    fn vacuum(&self) -> bool {
        lock_world(&self.world).vacuum()
    }

    fn is_attached(&self) -> bool {
        lock_world(&self.world).held_object().is_some()
    }

    fn seal_failure(&self) -> Option<String> {
        lock_world(&self.world)
            .last_seal_failure()
            .map(|(object, failure)| format!("object {object}: {failure}"))
    }
}
