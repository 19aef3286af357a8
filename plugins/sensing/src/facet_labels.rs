//! The label image of facet growing, kept over a band of the image's rows: all of them, or
//! one segment's rows and the row above and below.
//!
//! Growing the facets of one segment touches only the segment's pixels and their 4-neighbours,
//! all inside that band; a whole-image label image and mask per segment cost more to fill than
//! the growth itself. The band holds both: a slot is a facet's index, [`NONE`] (free), or
//! [`OUTSIDE`] (in the band but outside the mask, which growth treats as taken). Whole rows keep
//! a pixel's slot at a fixed offset from its index, so no lookup divides.

use crate::OrganisedCloud;

/// A pixel in no facet (yet).
pub(crate) const NONE: u32 = u32::MAX;
/// A pixel outside the mask: never a seed, never joined.
pub(crate) const OUTSIDE: u32 = u32::MAX - 1;

/// Facet labels over the pixels `first..first + slots.len()` (whole rows) of an image `width`
/// pixels wide and `height` high.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FacetLabels {
    width: usize,
    height: usize,
    first: usize,
    /// Whether any slot may be [`OUTSIDE`].
    masked: bool,
    slots: Vec<u32>,
}

impl FacetLabels {
    /// The whole image of `cloud`; pixels outside `mask` (when given) are [`OUTSIDE`].
    pub(crate) fn whole(cloud: &OrganisedCloud, mask: Option<&[bool]>) -> Self {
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
            first: 0,
            masked: mask.is_some(),
            slots,
        }
    }

    /// The rows of `pixels` and the rows next to them (within the image); the pixels are
    /// [`NONE`], the rest of the band [`OUTSIDE`]. Every 4-neighbour of a pixel lies inside it.
    pub(crate) fn around(cloud: &OrganisedCloud, pixels: &[usize]) -> Self {
        let w = cloud.width.max(1);
        let (mut lo, mut hi) = (usize::MAX, 0);
        for &i in pixels {
            lo = lo.min(i);
            hi = hi.max(i);
        }
        let (first, end) = if pixels.is_empty() {
            (0, 0)
        } else {
            let (r_lo, r_hi) = (lo / w, hi / w);
            (r_lo.saturating_sub(1) * w, (r_hi + 2).min(cloud.height) * w)
        };
        let mut slots = vec![OUTSIDE; end - first];
        for &i in pixels {
            slots[i - first] = NONE;
        }
        FacetLabels {
            width: cloud.width,
            height: cloud.height,
            first,
            masked: true,
            slots,
        }
    }

    /// The slot of pixel `i`, inside the band.
    pub(crate) fn slot_of(&self, i: usize) -> usize {
        i - self.first
    }

    /// The slot of pixel `i` (inside the band) and its 4-neighbours inside the image as
    /// `(pixel, slot)`, in the order of [`OrganisedCloud::neighbours4`]. For a pixel of the
    /// band's mask the neighbours are inside the band too.
    pub(crate) fn around_pixel(&self, i: usize) -> (usize, [Option<(usize, usize)>; 4]) {
        let w = self.width;
        let (r, c) = (i / w, i % w);
        let s = i - self.first;
        let left = (c > 0).then(|| (i - 1, s - 1));
        let right = (c + 1 < w).then_some((i + 1, s + 1));
        let up = (r > 0).then(|| (i - w, s - w));
        let down = (r + 1 < self.height).then_some((i + w, s + w));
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
        i.checked_sub(self.first)
            .and_then(|s| self.slots.get(s))
            .copied()
            .filter(|&l| l != NONE && l != OUTSIDE)
    }

    /// The whole-image label image: the facet's index, `u32::MAX` for pixels in none.
    pub(crate) fn into_image(self) -> Vec<u32> {
        let n = self.width * self.height;
        let unmask = |l: u32| if l == OUTSIDE { NONE } else { l };
        if self.first == 0 && self.slots.len() == n {
            let mut slots = self.slots;
            if self.masked {
                for l in &mut slots {
                    *l = unmask(*l);
                }
            }
            return slots;
        }
        let mut image = vec![NONE; n];
        let band = &mut image[self.first..self.first + self.slots.len()];
        for (out, &l) in band.iter_mut().zip(&self.slots) {
            *out = unmask(l);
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

    /// The growth of a segment over its band of rows gives the facets (pixels in growth order, planes to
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
            // A band along the image's top and left borders, to check the band's clamping,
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
