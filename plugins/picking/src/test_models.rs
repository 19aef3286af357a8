//! The object model the unit tests of this crate share: the default scene's soap bar, as its
//! asset file describes it.

use tightpack_workcell::CuboidModel;
use tightpack_workcell::scene::Scene;

/// The 90 x 60 x 30 mm soap bar of `assets/objects/soap.yaml`.
pub(crate) fn soap_bar() -> CuboidModel {
    Scene::default_embedded()
        .model("soap")
        .cloned()
        .expect("the default scene has a soap bar")
}
