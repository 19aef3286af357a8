//! The label image of facet growing, kept over a window of the image: the whole image, or one
//! segment's bounding box grown by a pixel on every side.
//!
//! Growing the facets of one segment touches only the segment's pixels and their 4-neighbours,
//! all inside the grown box; a whole-image label image and mask per segment cost more to fill
//! than the growth itself. The window holds both: a slot is a facet's index, [`NONE`] (free),
//! or [`OUTSIDE`] (in the window but outside the mask, which growth treats as taken).

use crate::OrganisedCloud;

/// A pixel in no facet (yet).
pub(crate) const NONE: u32 = u32::MAX;
/// A pixel outside the mask: never a seed, never joined.
pub(crate) const OUTSIDE: u32 = u32::MAX - 1;

/// Facet labels over a window of rows `r0..r0 + rows` and columns `c0..c0 + cols` of an image
/// `width` pixels wide.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FacetLabels {
    width: usize,
    height: usize,
    r0: usize,
    c0: usize,
    rows: usize,
    cols: usize,
    /// Whether any slot may be [`OUTSIDE`].
    masked: bool,
    slots: Vec<u32>,
}

impl FacetLabels {
    /// The whole image of `cloud`; pixels outside `mask` (when given) are [`OUTSIDE`].
    pub(crate) fn whole(cloud: &OrganisedCloud, mask: Option<&[bool]>) -> Self {
        let masked = mask.is_some();
        let slots = match mask {
            Some(m) => m
                .iter()
                .map(|&in_mask| if in_mask { NONE } else { OUTSIDE })
                .collect(),
            None => vec![NONE; cloud.len()],
        };
        FacetLabels {
            width: cloud.width,
            height: cloud.height,
            r0: 0,
            c0: 0,
            rows: cloud.height,
            cols: cloud.width,
            masked,
            slots,
        }
    }

    /// The bounding box of `pixels` grown by one pixel (within the image); the pixels are
    /// [`NONE`], the rest of the box [`OUTSIDE`]. Every 4-neighbour of a pixel lies inside it.
    pub(crate) fn around(cloud: &OrganisedCloud, pixels: &[usize]) -> Self {
        let w = cloud.width.max(1);
        let (mut r_lo, mut r_hi, mut c_lo, mut c_hi) = (usize::MAX, 0, usize::MAX, 0);
        for &i in pixels {
            let (r, c) = (i / w, i % w);
            r_lo = r_lo.min(r);
            r_hi = r_hi.max(r);
            c_lo = c_lo.min(c);
            c_hi = c_hi.max(c);
        }
        if pixels.is_empty() {
            return FacetLabels {
                width: cloud.width,
                height: cloud.height,
                r0: 0,
                c0: 0,
                rows: 0,
                cols: 0,
                masked: true,
                slots: Vec::new(),
            };
        }
        let (r0, c0) = (r_lo.saturating_sub(1), c_lo.saturating_sub(1));
        let rows = (r_hi + 2).min(cloud.height) - r0;
        let cols = (c_hi + 2).min(cloud.width) - c0;
        let mut slots = vec![OUTSIDE; rows * cols];
        for &i in pixels {
            slots[(i / w - r0) * cols + (i % w - c0)] = NONE;
        }
        FacetLabels {
            width: cloud.width,
            height: cloud.height,
            r0,
            c0,
            rows,
            cols,
            masked: true,
            slots,
        }
    }

    /// The slot of pixel `i`, inside the window. `WHOLE` says that the window is the whole
    /// image (made by [`FacetLabels::whole`]): the slot is then the pixel, and the whole-image
    /// growth is compiled without the window's arithmetic.
    pub(crate) fn slot_of<const WHOLE: bool>(&self, i: usize) -> usize {
        if WHOLE {
            i
        } else {
            (i / self.width - self.r0) * self.cols + (i % self.width - self.c0)
        }
    }

    /// The slot of pixel `i` of the image, `None` outside the window.
    fn slot(&self, i: usize) -> Option<usize> {
        let (r, c) = (i / self.width, i % self.width);
        (r >= self.r0 && r < self.r0 + self.rows && c >= self.c0 && c < self.c0 + self.cols)
            .then(|| (r - self.r0) * self.cols + (c - self.c0))
    }

    /// The slot of pixel `i` (inside the window) and its 4-neighbours inside the image as
    /// `(pixel, slot)`, in the order of [`OrganisedCloud::neighbours4`]. For a pixel of the
    /// window's mask the neighbours are inside the window too.
    /// `WHOLE` as for [`FacetLabels::slot_of`].
    pub(crate) fn around_pixel<const WHOLE: bool>(
        &self,
        i: usize,
    ) -> (usize, [Option<(usize, usize)>; 4]) {
        let w = self.width;
        let (r, c) = (i / w, i % w);
        let (s, cols) = if WHOLE {
            (i, w)
        } else {
            ((r - self.r0) * self.cols + (c - self.c0), self.cols)
        };
        let left = (c > 0).then(|| (i - 1, s - 1));
        let right = (c + 1 < w).then_some((i + 1, s + 1));
        let up = (r > 0).then(|| (i - w, s - cols));
        let down = (r + 1 < self.height).then_some((i + w, s + cols));
        (s, [left, right, up, down])
    }

    /// The content of a slot.
    pub(crate) fn get(&self, slot: usize) -> u32 {
        self.slots[slot]
    }

    /// Sets a slot's content.
    pub(crate) fn set(&mut self, slot: usize, label: u32) {
        self.slots[slot] = label;
    }

    /// The facet of pixel `i` of the image, `None` when it is in none.
    pub(crate) fn facet_of(&self, i: usize) -> Option<u32> {
        self.slot(i)
            .map(|s| self.slots[s])
            .filter(|&l| l != NONE && l != OUTSIDE)
    }

    /// The whole-image label image: the facet's index, `u32::MAX` for pixels in none.
    pub(crate) fn into_image(self) -> Vec<u32> {
        let n = self.width * self.height;
        if self.rows == self.height && self.cols == self.width {
            let mut slots = self.slots;
            if !self.masked {
                return slots;
            }
            for l in &mut slots {
                if *l == OUTSIDE {
                    *l = NONE;
                }
            }
            return slots;
        }
        let mut image = vec![NONE; n];
        if self.cols == 0 {
            return image;
        }
        for (k, row) in self.slots.chunks_exact(self.cols).enumerate() {
            let start = (self.r0 + k) * self.width + self.c0;
            for (out, &l) in image[start..start + self.cols].iter_mut().zip(row) {
                *out = if l == OUTSIDE { NONE } else { l };
            }
        }
        image
    }
}

#[cfg(test)]
mod tests {
    use crate::facet_growing::grow_segment_facets;
    use crate::test_scene::{frame, pile, source_bin};
    use crate::{
        CloudPreparation, FacetGrowing, InstanceSegmenter, RegionGrowingSegmenter, grow_facets,
        grow_facets_in, prepare_cloud,
    };

    /// The windowed growth of a segment gives the facets (pixels in growth order, planes to
    /// the bit) and labels of the whole-image growth with the segment as the mask, on noisy
    /// piles: segments at the image's border and segments with holes included.
    #[test]
    fn a_segment_grows_the_facets_and_labels_of_the_whole_image_masked() {
        let bin = source_bin();
        let params = FacetGrowing::default();
        let mut compared = 0;
        for seed in 0..4 {
            let poses = pile(&bin, 9 + seed as usize, seed);
            let f = frame(&bin, &poses, true, seed);
            let cloud = prepare_cloud(&f, &bin, &CloudPreparation::default()).expect("points");
            let mut segments: Vec<Vec<usize>> = RegionGrowingSegmenter::default()
                .segment(&cloud, &f)
                .into_iter()
                .map(|s| s.pixels)
                .collect();
            // A band along the image's top and left borders, to check the window's clamping,
            // and no pixel at all.
            segments.push(
                (0..cloud.len())
                    .filter(|&i| i % cloud.width < 3 || i < 3 * cloud.width)
                    .collect(),
            );
            segments.push(Vec::new());
            for pixels in segments {
                let mut mask = vec![false; cloud.len()];
                for &i in &pixels {
                    mask[i] = true;
                }
                let (whole_facets, whole_labels) = grow_facets(&cloud, Some(&mask), &params);
                let (facets, labels) = grow_segment_facets(&cloud, &pixels, &params);
                assert_eq!(facets, whole_facets);
                for (i, &l) in whole_labels.iter().enumerate() {
                    assert_eq!(
                        labels.facet_of(i),
                        (l != u32::MAX).then_some(l),
                        "pixel {i}"
                    );
                }
                assert_eq!(labels.into_image(), whole_labels);
                assert_eq!(grow_facets_in(&cloud, &pixels, &params).1, whole_labels);
                compared += 1;
            }
        }
        assert!(compared > 20, "{compared} segments compared");
    }
}
