//! Region growing of planar facets over an organised cloud.
//!
//! A facet is a connected set of pixels on one smooth surface: neighbours join when their
//! normals agree, when the step between them stays within the noise of the tangent plane, and
//! when the pixel's normal stays close to the facet's mean normal, so growth stops at the crease
//! between two faces of a box and at the depth edge between a box and what lies below it.

use std::collections::VecDeque;

use tightpack_workcell::nalgebra::Vector3;

use crate::facet_labels::{FacetLabels, NONE, OUTSIDE};
use crate::{OrganisedCloud, PlaneFit};

/// Thresholds of facet growing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FacetGrowing {
    /// Largest angle between the normals of two neighbouring pixels, degrees.
    pub neighbour_angle_deg: f64,
    /// Largest angle between a pixel's normal and its facet's mean normal, degrees.
    pub facet_angle_deg: f64,
    /// Largest distance of a neighbour from a pixel's tangent plane, metres (covers the depth
    /// noise of two pixels; a larger step is a depth edge).
    pub plane_step: f64,
    /// Largest angle between a seed's normal and its four neighbours', degrees: seeds are
    /// taken in smooth interiors, never on a crease.
    pub seed_angle_deg: f64,
    /// Facets with fewer pixels are discarded.
    pub min_pixels: usize,
    /// Once every facet's plane is fitted, neighbouring pixels within this distance of a
    /// facet's plane (metres; at least three times the fit's RMS) join it whatever their normal.
    pub edge_plane_distance: f64,
}

impl Default for FacetGrowing {
    fn default() -> Self {
        FacetGrowing {
            neighbour_angle_deg: 10.0,
            facet_angle_deg: 18.0,
            plane_step: 0.0035,
            seed_angle_deg: 4.0,
            min_pixels: 40,
            edge_plane_distance: 0.002,
        }
    }
}

/// One planar facet: its pixels and the plane fitted to their points.
#[derive(Debug, Clone, PartialEq)]
pub struct Facet {
    /// Pixel indices, in growth order.
    pub pixels: Vec<usize>,
    /// The least-squares plane, normal towards the camera.
    pub plane: PlaneFit,
}

/// Grows facets over the valid pixels of `cloud` (restricted to `mask` when given).
///
/// Returns the facets and a label image (`u32::MAX` for pixels in no facet; otherwise the
/// facet's index in the returned list).
pub fn grow_facets(
    cloud: &OrganisedCloud,
    mask: Option<&[bool]>,
    params: &FacetGrowing,
) -> (Vec<Facet>, Vec<u32>) {
    let mut labels = FacetLabels::whole(cloud, mask);
    let facets = match mask {
        // Seeds are tried in pixel order either way; with a mask only its pixels can seed.
        Some(m) => grow(cloud, &mut labels, (0..m.len()).filter(|&i| m[i]), params),
        None => grow(cloud, &mut labels, 0..cloud.len(), params),
    };
    (facets, labels.into_image())
}

/// Grows facets over the pixels of one segment (sorted row-major): the segment's pixels are
/// the only seeds, so the cost follows the segment's size, not the image's.
///
/// The same facets and label image as [`grow_facets`] with the segment's pixels as the mask.
pub fn grow_facets_in(
    cloud: &OrganisedCloud,
    pixels: &[usize],
    params: &FacetGrowing,
) -> (Vec<Facet>, Vec<u32>) {
    let (facets, labels) = grow_segment_facets(cloud, pixels, params);
    (facets, labels.into_image())
}

/// [`grow_facets_in`] with the labels kept over the segment's rows (and the rows next to them)
/// only: filling a whole-image label image and mask per segment cost more than the growth.
pub(crate) fn grow_segment_facets(
    cloud: &OrganisedCloud,
    pixels: &[usize],
    params: &FacetGrowing,
) -> (Vec<Facet>, FacetLabels) {
    let mut labels = FacetLabels::around(cloud, pixels);
    let mut seeds = pixels.to_vec();
    seeds.sort_unstable();
    let facets = grow(cloud, &mut labels, seeds, params);
    (facets, labels)
}

/// Grows the facets from `seeds` over the pixels free in `labels` (which it fills).
fn grow(
    cloud: &OrganisedCloud,
    labels: &mut FacetLabels,
    seeds: impl IntoIterator<Item = usize>,
    params: &FacetGrowing,
) -> Vec<Facet> {
    let cos_neighbour = params.neighbour_angle_deg.to_radians().cos();
    let cos_facet = params.facet_angle_deg.to_radians().cos();
    let cos_seed = params.seed_angle_deg.to_radians().cos();
    let mut facets = Vec::new();
    let mut queue = VecDeque::new();
    let mut members = Vec::new();
    let camera = cloud.camera_position();
    for seed in seeds {
        // A free slot is inside the mask; `has_normal` completes the pixel's usability.
        let seed_slot = labels.slot_of(seed);
        if labels.get(seed_slot) != NONE || !cloud.has_normal(seed) {
            continue;
        }
        let (_, around) = labels.around_pixel(seed);
        let ns = cloud.normals[seed];
        // A neighbour that is already in a facet is still usable here: only the mask and the
        // normal count.
        let smooth = around.into_iter().flatten().all(|(j, sj)| {
            labels.get(sj) != OUTSIDE
                && cloud.has_normal(j)
                && cloud.normals[j].dot(&ns) >= cos_seed
        });
        if !smooth {
            continue;
        }
        let label = facets.len() as u32;
        members.clear();
        queue.clear();
        labels.set(seed_slot, label);
        queue.push_back(seed);
        let mut normal_sum: Vector3<f64> = Vector3::zeros();
        while let Some(i) = queue.pop_front() {
            members.push(i);
            normal_sum += cloud.normals[i];
            let mean = normal_sum.normalize();
            let (pi, ni) = (cloud.points[i], cloud.normals[i]);
            let (_, around) = labels.around_pixel(i);
            for (j, sj) in around.into_iter().flatten() {
                if labels.get(sj) != NONE || !cloud.has_normal(j) {
                    continue;
                }
                let nj = cloud.normals[j];
                if nj.dot(&ni) < cos_neighbour || nj.dot(&mean) < cos_facet {
                    continue;
                }
                if ni.dot(&(cloud.points[j] - pi)).abs() > params.plane_step {
                    continue;
                }
                labels.set(sj, label);
                queue.push_back(j);
            }
        }
        let plane = (members.len() >= params.min_pixels)
            .then(|| PlaneFit::fit(members.iter().map(|&i| &cloud.points[i])))
            .flatten();
        match plane {
            Some(plane) => facets.push(Facet {
                pixels: members.clone(),
                plane: plane.oriented_towards(&camera),
            }),
            None => {
                for &i in &members {
                    labels.set(labels.slot_of(i), NONE);
                }
            }
        }
    }
    extend_to_planes(cloud, params, &mut facets, labels);
    facets
}

/// Normals are blurred over the averaging window next to a crease or a tilt change, so growth
/// stops a few pixels short of a face's edge; the points there still lie on the face's plane.
/// All facets are extended at once, breadth first, over unlabelled pixels within the plane
/// distance (so two facets meeting at a shallow edge each take their side of the seam), then
/// refitted.
fn extend_to_planes(
    cloud: &OrganisedCloud,
    params: &FacetGrowing,
    facets: &mut [Facet],
    labels: &mut FacetLabels,
) {
    let tolerances: Vec<f64> = facets
        .iter()
        .map(|f| params.edge_plane_distance.max(3.0 * f.plane.rms))
        .collect();
    let mut queue: VecDeque<usize> = facets
        .iter()
        .flat_map(|f| f.pixels.iter().copied())
        .collect();
    while let Some(i) = queue.pop_front() {
        let (slot, around) = labels.around_pixel(i);
        let label = labels.get(slot);
        let facet = &mut facets[label as usize];
        for (j, sj) in around.into_iter().flatten() {
            // A pixel outside the mask is `OUTSIDE`, never `NONE`.
            if labels.get(sj) != NONE
                || !cloud.valid[j]
                || facet.plane.distance(&cloud.points[j]).abs() > tolerances[label as usize]
                || (cloud.points[j] - cloud.points[i]).norm() > params.plane_step * 3.0
            {
                continue;
            }
            labels.set(sj, label);
            facet.pixels.push(j);
            queue.push_back(j);
        }
    }
    let camera = cloud.camera_position();
    for facet in facets.iter_mut() {
        if let Some(plane) = PlaneFit::fit(facet.pixels.iter().map(|&i| &cloud.points[i])) {
            facet.plane = plane.oriented_towards(&camera);
        }
    }
}
