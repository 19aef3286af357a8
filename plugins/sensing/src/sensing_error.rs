//! Why a sensing step could not produce a result.
//!
//! These are runtime failures of perception on real data (an empty bin, a frame with no depth),
//! not programming errors: the nodes turn them into `Failure` with the message as the reason.

/// A sensing step failed on the data it was given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensingError {
    /// The frame's image buffers do not match its intrinsics.
    #[error(
        "frame from camera `{camera}` is malformed: {width}×{height} pixels expected, depth has {depth_len} values"
    )]
    MalformedFrame {
        /// The capturing camera.
        camera: String,
        /// Width from the intrinsics.
        width: u32,
        /// Height from the intrinsics.
        height: u32,
        /// Length of the depth buffer.
        depth_len: usize,
    },
    /// No pixel of the frame measured a point inside the bin above its floor.
    #[error("no depth inside bin `{bin}`: the frame shows nothing above the floor")]
    EmptyBin {
        /// The bin's name.
        bin: String,
    },
    /// Points were seen, but no segment passed the size and confidence filters.
    #[error(
        "no valid segment in bin `{bin}`: {segments} segments, none with ≥ {min_pixels} pixels and confidence ≥ {min_confidence}"
    )]
    NoValidSegment {
        /// The bin's name.
        bin: String,
        /// Segments found before filtering.
        segments: usize,
        /// The pixel-count filter.
        min_pixels: usize,
        /// The confidence filter.
        min_confidence: f64,
    },
    /// No estimate could be given a pose of the required model.
    #[error("no object of model `{model}` could be fitted to the segments")]
    NoPoseFound {
        /// The model's name.
        model: String,
    },
    /// The object's up face offers no flat patch the cup can seal on.
    #[error(
        "no pickable patch on object {segment}: the largest flat disc has radius {best_radius_mm:.1} mm, the cup needs {cup_radius_mm:.1} mm"
    )]
    NoPickablePatch {
        /// The segment id of the object.
        segment: u32,
        /// Largest flat radius found, millimetres.
        best_radius_mm: f64,
        /// The cup's radius, millimetres.
        cup_radius_mm: f64,
    },
    /// Nothing was seen hanging below the cup.
    #[error("no held object seen below the cup ({points} points in the search volume)")]
    NoHeldObject {
        /// Points found below the cup.
        points: usize,
    },
    /// Every fit of the held object hangs by a face its own points contradict.
    #[error(
        "the held object is unclear: the best fit hangs by face {face} ({:.0} mm below the lip), its points reach {:.0} mm (confidence {confidence:.2})",
        height * 1000.0,
        reach * 1000.0
    )]
    HeldObjectUnclear {
        /// The face the most confident fit is held by, `+x` … `-z`.
        face: &'static str,
        /// The model's height on that face, metres.
        height: f64,
        /// How far the fit's points reach below the lip, metres.
        reach: f64,
        /// The fit's confidence.
        confidence: f64,
    },
    /// A required input was missing from the scene.
    #[error("{0}")]
    Scene(String),
}
