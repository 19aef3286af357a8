//! Splitting a segment that holds several boxes whose faces lie on one plane.
//!
//! Two boxes resting side by side at the same height show one continuous, coplanar top: no
//! crease and no depth edge separates them, so region growing returns one segment. Knowing the
//! model's face sizes, the segment is *peeled*: every edge of its outline's convex hull is a
//! candidate box side, and from each end of such an edge a rectangle of each face class, in
//! either orientation, is laid inwards. The rectangle that holds the most of the segment's
//! points while being filled (the points it holds over the number its area should show) is one
//! box; its points form a segment, and the rest is peeled again.

use tightpack_workcell::nalgebra::{Point2, Vector2};
use tightpack_workcell::{CuboidModel, FaceAxis};

use crate::Facet;
use crate::face_rectangle::convex_hull;
use crate::facet_growing::grow_segment_facets;
use crate::{FacetGrowing, InstanceSegment, OrganisedCloud, PlaneFit};

/// Points counted per rectangle hypothesis: one in this many.
const SAMPLE: usize = 4;

/// One box laid along a hull edge: `w` along `dir` from `corner`, `h` along `inward`.
struct BoxHypothesis {
    count: usize,
    corner: Point2<f64>,
    dir: Vector2<f64>,
    inward: Vector2<f64>,
    w: f64,
    h: f64,
}

/// Settings of merged-segment splitting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MergedSegmentSplit {
    /// Points farther than this (metres) from the segment's plane are left out of the peeling.
    pub plane_distance: f64,
    /// Fewest points a rectangle must hold over those its area should show.
    pub min_fill: f64,
    /// Peeling stops when fewer points than this are left.
    pub min_pixels: usize,
    /// Rectangles are shrunk by this margin (metres) on every side when counting, so that a
    /// neighbour's edge points across a narrow gap are not counted.
    pub margin: f64,
}

impl Default for MergedSegmentSplit {
    fn default() -> Self {
        MergedSegmentSplit {
            plane_distance: 0.005,
            min_fill: 0.85,
            min_pixels: 300,
            margin: 0.0015,
        }
    }
}

impl MergedSegmentSplit {
    /// Splits `segment` into one segment per box of `model` found on its plane; returns the
    /// segment unchanged when no split is found. Ids of the parts are `first_id`, `first_id+1`…
    pub fn split(
        &self,
        cloud: &OrganisedCloud,
        segment: &InstanceSegment,
        model: &CuboidModel,
        growing: &FacetGrowing,
        first_id: u32,
    ) -> Vec<InstanceSegment> {
        let (facets, _) = grow_segment_facets(cloud, &segment.pixels, growing);
        self.split_on(cloud, segment, model, &facets, first_id)
    }

    /// [`MergedSegmentSplit::split`] with the segment's facets grown already.
    pub(crate) fn split_on(
        &self,
        cloud: &OrganisedCloud,
        segment: &InstanceSegment,
        model: &CuboidModel,
        facets: &[Facet],
        first_id: u32,
    ) -> Vec<InstanceSegment> {
        // The plane of the segment's largest facet (a merged segment may also hold side faces).
        let Some(largest) = facets.iter().max_by_key(|f| f.pixels.len()) else {
            return vec![segment.clone()];
        };
        let plane: PlaneFit = largest.plane;
        let (e1, e2) = plane.basis();
        let on_plane: Vec<(usize, Point2<f64>)> = segment
            .pixels
            .iter()
            .filter(|&&i| {
                plane.distance(&cloud.points[i]).abs() <= self.plane_distance
                    && (cloud.normals[i] == tightpack_workcell::nalgebra::Vector3::zeros()
                        || cloud.normals[i].dot(&plane.normal) >= 0.9)
            })
            .map(|&i| {
                let d = cloud.points[i] - plane.centroid;
                (i, Point2::new(d.dot(&e1), d.dot(&e2)))
            })
            .collect();
        // Mean area a pixel covers on this plane.
        let view = (cloud.camera_position() - plane.centroid).normalize();
        let z = cloud
            .base_from_camera
            .inverse_transform_point(&plane.centroid)
            .z;
        let pixel_area = (z / cloud.intrinsics.fx) * (z / cloud.intrinsics.fy)
            / plane.normal.dot(&view).abs().max(0.2);
        let faces: Vec<(f64, f64)> = FaceAxis::ALL
            .iter()
            .flat_map(|&a| {
                let (x, y) = model.face_dims(a);
                [(x, y), (y, x)]
            })
            .collect();
        let mut left = on_plane;
        let mut parts = Vec::new();
        while left.len() >= self.min_pixels {
            let pts: Vec<Point2<f64>> = left.iter().map(|p| p.1).collect();
            let best = self.best_box(&pts, &faces, pixel_area);
            // The box claims its points up to its edges (and the margin beyond, for the
            // noise), not only the shrunk rectangle that was counted.
            let best = best.map(|b| {
                let BoxHypothesis {
                    count,
                    corner,
                    dir,
                    inward,
                    w,
                    h,
                } = b;
                let m = self.margin;
                let claimed: Vec<bool> = pts
                    .iter()
                    .map(|p| {
                        let d = p - corner;
                        let (s, t) = (d.dot(&dir), d.dot(&inward));
                        s > -m && s < w + m && t > -m && t < h + m
                    })
                    .collect();
                (count, claimed)
            });
            let Some((count, inside)) = best else {
                break;
            };
            if count < self.min_pixels {
                break;
            }
            let mut taken = Vec::with_capacity(count);
            let mut rest = Vec::with_capacity(left.len());
            for (p, is_in) in left.into_iter().zip(inside) {
                if is_in {
                    taken.push(p);
                } else {
                    rest.push(p);
                }
            }
            parts.push(taken);
            left = rest;
        }
        if parts.len() < 2 {
            return vec![segment.clone()];
        }
        parts
            .into_iter()
            .enumerate()
            .map(|(k, part)| {
                let mut pixels: Vec<usize> = part.into_iter().map(|p| p.0).collect();
                pixels.sort_unstable();
                InstanceSegment {
                    id: first_id + k as u32,
                    pixels,
                    confidence: segment.confidence,
                }
            })
            .collect()
    }

    /// The filled rectangle laid inwards from a hull edge of `pts` that holds the most of
    /// them (a face class of `faces`, in either orientation, from either end of the edge);
    /// `None` when no rectangle is filled to `min_fill` of the points its area should show.
    fn best_box(
        &self,
        pts: &[Point2<f64>],
        faces: &[(f64, f64)],
        pixel_area: f64,
    ) -> Option<BoxHypothesis> {
        let hull = convex_hull(pts);
        let mut best: Option<BoxHypothesis> = None;
        for k in 0..hull.len() {
            let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
            let edge = b - a;
            let length = edge.norm();
            if length < 0.01 {
                continue;
            }
            let along = edge / length;
            // The hull is counter-clockwise: its inside is to the left of every edge.
            let inward = Vector2::new(-along.y, along.x);
            for (corner, dir) in [(a, along), (b, -along)] {
                for &(w, h) in faces {
                    // Counted on every SAMPLE-th point: the fill test needs no more.
                    let m = self.margin;
                    let count = pts
                        .iter()
                        .step_by(SAMPLE)
                        .filter(|p| {
                            let d = *p - corner;
                            let (s, t) = (d.dot(&dir), d.dot(&inward));
                            s > m && s < w - m && t > m && t < h - m
                        })
                        .count()
                        * SAMPLE;
                    let expected = (w - 2.0 * m) * (h - 2.0 * m) / pixel_area;
                    if (count as f64) < self.min_fill * expected {
                        continue;
                    }
                    if best.as_ref().is_none_or(|b| count > b.count) {
                        best = Some(BoxHypothesis {
                            count,
                            corner,
                            dir,
                            inward,
                            w,
                            h,
                        });
                    }
                }
            }
        }
        best
    }
}
