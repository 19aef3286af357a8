//! Shaded colour for a rasterized view: Lambert diffuse from the scene's point light plus
//! ambient, computed per pixel in linear light and written as sRGB.
//!
//! Shading is deferred: the rasterizer keeps only the nearest face per pixel, and this pass
//! lights the surface point that the pixel's depth gives. Shadows are not cast.

use std::sync::OnceLock;

use nalgebra::Vector3;
use tightpack_workcell::scene::PointLight;
use tightpack_workcell::{CameraIntrinsics, Pose};

use crate::render::{DepthRaster, NO_SURFACE, RenderSolid};

/// The colour of pixels that see no surface (the room far behind the workcell).
pub const BACKGROUND_COLOUR: [u8; 3] = [24, 26, 30];

/// Shades every pixel of `raster` (drawn from `solids` by a camera with `intrinsics` at
/// `camera_from_base`) under `light`.
pub fn shade(
    raster: &DepthRaster,
    intrinsics: &CameraIntrinsics,
    camera_from_base: &Pose,
    solids: &[RenderSolid],
    light: &PointLight,
) -> Vec<[u8; 3]> {
    let mut depth = Vec::new();
    let mut mask = Vec::new();
    shade_with_depth_and_mask(
        raster,
        intrinsics,
        camera_from_base,
        solids,
        light,
        &mut depth,
        &mut mask,
    )
}

/// [`shade`], also filling `depth` (metres, 0 where nothing is drawn) and `mask` (0, or
/// `k + 1` where object `k` is seen) in the same pass over the raster.
pub(crate) fn shade_with_depth_and_mask(
    raster: &DepthRaster,
    intrinsics: &CameraIntrinsics,
    camera_from_base: &Pose,
    solids: &[RenderSolid],
    light: &PointLight,
    depth: &mut Vec<f32>,
    mask: &mut Vec<u16>,
) -> Vec<[u8; 3]> {
    let to_linear = srgb_to_linear_table();
    let to_srgb = linear_to_srgb_table();
    let ambient = light.ambient as f32;
    let intensity = light.intensity as f32;
    let peak = (ambient + intensity).max(f32::MIN_POSITIVE);
    // Radiance is quantised to RADIANCE_LEVELS steps of [0, peak]; each solid gets a row of
    // one flat table from radiance level to its shaded sRGB colour, so a pixel costs one
    // lookup. A last row, all background colour, serves the pixels that see nothing: the
    // lookup needs no branch.
    let mut palette: Vec<[u8; 3]> = Vec::with_capacity((solids.len() + 1) * RADIANCE_LEVELS);
    for s in solids {
        let albedo = s.colour.map(|c| to_linear[c as usize]);
        palette.extend((0..RADIANCE_LEVELS).map(|level| {
            let radiance = peak * level as f32 / (RADIANCE_LEVELS - 1) as f32;
            albedo.map(|a| to_srgb[linear_index(a * radiance)])
        }));
    }
    let background_row = (solids.len() * RADIANCE_LEVELS) as u32;
    palette.extend([BACKGROUND_COLOUR; RADIANCE_LEVELS]);
    let light_c: Vector3<f32> = (camera_from_base * light.position).coords.cast::<f32>();
    // On a flat face n·(L − p) is the same for every point p of the face: the light's height
    // above the face's plane. Only the distance |L − p| changes from pixel to pixel.
    let faces: Vec<(f32, u32, u16)> = raster
        .surfaces
        .iter()
        .map(|s| {
            let label = solids[s.solid as usize]
                .instance
                .map_or(0, |k| k.saturating_add(1));
            (
                s.camera_normal.dot(&light_c) - s.plane_offset,
                s.solid * RADIANCE_LEVELS as u32,
                label,
            )
        })
        .collect();
    let level_scale = intensity / peak * (RADIANCE_LEVELS - 1) as f32;
    let ambient_level = ambient / peak * (RADIANCE_LEVELS - 1) as f32 + 0.5;
    let width = raster.width as usize;
    // The viewing ray through each column and row: p = (ray_x[u]·z, ray_y[v]·z, z).
    let ray_x: Vec<f32> = (0..raster.width)
        .map(|u| ((f64::from(u) - intrinsics.cx) / intrinsics.fx) as f32)
        .collect();

    let n = raster.surface.len();
    // Every pixel of the colour, depth and mask is written below: the colour and mask are
    // built row by row, and a depth buffer kept from the last frame is not cleared first.
    let mut colour = Vec::with_capacity(n);
    if depth.len() != n || width == 0 {
        depth.clear();
        depth.resize(n, 0.0);
    }
    mask.clear();
    mask.reserve(n);
    if width == 0 {
        colour.resize(n, BACKGROUND_COLOUR);
        mask.resize(n, 0);
        return colour;
    }
    // Per row, in three steps so that the arithmetic of the middle one runs on whole rows
    // (the compiler vectorises it): gather each pixel's face, compute its palette entry (its
    // solid's row and its light level), look its colour up.
    let mut heights = vec![0.0f32; width];
    let mut row_of = vec![0u32; width];
    let mut entries = vec![0u32; width];
    let rows = raster
        .surface
        .chunks_exact(width)
        .zip(raster.inverse_depth.chunks_exact(width))
        .zip(depth.chunks_exact_mut(width));
    for (v, ((surfaces, inverse_depths), depth_row)) in rows.enumerate() {
        let ray_y = ((v as f64 - intrinsics.cy) / intrinsics.fy) as f32;
        mask.extend(heights.iter_mut().zip(row_of.iter_mut()).zip(surfaces).map(
            |((h, row), &s)| {
                let label;
                (*h, *row, label) = if s == NO_SURFACE {
                    (0.0, background_row, 0)
                } else {
                    faces[s as usize]
                };
                label
            },
        ));
        for ((((entry, d), (&h, &row)), &w), &rx) in entries
            .iter_mut()
            .zip(depth_row.iter_mut())
            .zip(heights.iter().zip(&row_of))
            .zip(inverse_depths)
            .zip(&ray_x)
        {
            // The surface point p = z · (rx, ray_y, 1); Lambert is h / |L − p| for a face
            // turned to the light (h > 0), else 0. Background pixels (w = 0) come out as
            // garbage levels here, within the palette's row of background colour.
            let z = 1.0 / w.max(f32::MIN_POSITIVE);
            *d = if w > 0.0 { z } else { 0.0 };
            let dx = light_c.x - rx * z;
            let dy = light_c.y - ray_y * z;
            let dz = light_c.z - z;
            let lambert = (h.max(0.0) / (dx * dx + dy * dy + dz * dz).sqrt()).min(1.0);
            // Lambert + ambient as a palette level (truncating a non-negative value rounds,
            // thanks to the 0.5 in `ambient_level`).
            *entry = row + palette_level(ambient_level + level_scale * lambert);
        }
        colour.extend(entries.iter().map(|&e| palette[e as usize]));
    }
    colour
}

/// The palette level of a light level: truncated, saturated to `[0, RADIANCE_LEVELS − 1]`
/// (NaN is 0), which is `(x as u32).min(RADIANCE_LEVELS − 1)`. Written in float and bit
/// operations that baseline x86-64 does on whole vectors (it converts floats to unsigned
/// integers a value at a time): the clamped value `c` plus 2²³ is `2²³ + round(c)` exactly
/// (ties to even; whole numbers are spaced 1 apart there), whose low bits are `round(c)`; one
/// less where that rounded up is `trunc(c)`.
fn palette_level(x: f32) -> u32 {
    const SHIFT: f32 = 8_388_608.0;
    let c = x.max(0.0).min((RADIANCE_LEVELS - 1) as f32);
    let shifted = c + SHIFT;
    let rounded = shifted.to_bits() - SHIFT.to_bits();
    rounded - u32::from(shifted - SHIFT > c)
}

/// Steps of light level between darkness and the brightest lit face.
const RADIANCE_LEVELS: usize = 256;

/// sRGB byte to linear intensity in `[0, 1]` (the IEC 61966-2-1 transfer function).
fn srgb_to_linear_table() -> &'static [f32; 256] {
    static TABLE: OnceLock<[f32; 256]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = [0.0; 256];
        for (i, v) in t.iter_mut().enumerate() {
            let c = i as f64 / 255.0;
            *v = if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            } as f32;
        }
        t
    })
}

/// Steps of the linear-to-sRGB table; fine enough that no byte is skipped in the darks.
const LINEAR_STEPS: usize = 4096;

/// The linear-to-sRGB table: entry `i` is the sRGB byte of linear intensity `i / LINEAR_STEPS`.
fn linear_to_srgb_table() -> &'static [u8; LINEAR_STEPS + 1] {
    static TABLE: OnceLock<[u8; LINEAR_STEPS + 1]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = [0u8; LINEAR_STEPS + 1];
        for (i, out) in t.iter_mut().enumerate() {
            let l = i as f64 / LINEAR_STEPS as f64;
            let c = if l <= 0.003_130_8 {
                12.92 * l
            } else {
                1.055 * l.powf(1.0 / 2.4) - 0.055
            };
            *out = (c * 255.0).round().clamp(0.0, 255.0) as u8;
        }
        t
    })
}

/// The table index of a linear intensity, clamped to `[0, 1]`.
fn linear_index(linear: f32) -> usize {
    (linear.clamp(0.0, 1.0) * LINEAR_STEPS as f32 + 0.5) as usize
}

/// Linear intensity (clamped to `[0, 1]`) to an sRGB byte.
#[cfg(test)]
fn linear_to_srgb(linear: f32) -> u8 {
    linear_to_srgb_table()[linear_index(linear)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The clamped conversion gives the level of the saturating unsigned one, on every
    /// value a light level can take and on the special ones.
    #[test]
    fn palette_levels_are_the_saturated_truncations() {
        let reference = |x: f32| (x as u32).min(RADIANCE_LEVELS as u32 - 1);
        let specials = [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MAX,
            f32::MIN,
            -0.0,
            0.0,
            f32::MIN_POSITIVE,
            254.999_98,
            255.0,
            255.000_02,
            255.999_98,
            256.0,
            2_147_483_520.0,
            2_147_483_648.0,
            4_294_967_296.0,
        ];
        for x in specials {
            assert_eq!(palette_level(x), reference(x), "{x}");
        }
        // Every float from -2 to 512 (all the values a light level takes, and beyond).
        let (lo, hi) = ((-2.0f32).to_bits(), 512.0f32.to_bits());
        for bits in (0..=hi).chain(0x8000_0000..=lo) {
            let x = f32::from_bits(bits);
            assert_eq!(palette_level(x), reference(x), "{x}");
        }
    }

    #[test]
    fn srgb_round_trips_through_linear() {
        let t = srgb_to_linear_table();
        for c in [0u8, 10, 64, 128, 200, 255] {
            let back = linear_to_srgb(t[c as usize]);
            assert!((i32::from(back) - i32::from(c)).abs() <= 1, "{c} -> {back}");
        }
    }

    #[test]
    fn a_face_turned_to_the_light_is_brighter_than_one_turned_away() {
        use nalgebra::Vector3;
        let k = CameraIntrinsics {
            width: 40,
            height: 40,
            fx: 40.0,
            fy: 40.0,
            cx: 19.5,
            cy: 19.5,
        };
        let solid = RenderSolid::cuboid(
            Pose::translation(0.0, 0.0, 1.0),
            Vector3::new(0.2, 0.2, 0.2),
            [200, 200, 200],
            None,
        );
        let solids = [solid];
        let raster = DepthRaster::render(&k, &Pose::identity(), &solids);
        let lit = PointLight {
            position: nalgebra::Point3::new(0.0, 0.0, 0.0),
            intensity: 0.8,
            ambient: 0.2,
        };
        let behind = PointLight {
            position: nalgebra::Point3::new(0.0, 0.0, 3.0),
            ..lit
        };
        let centre = 20 * 40 + 20;
        let a = shade(&raster, &k, &Pose::identity(), &solids, &lit)[centre];
        let b = shade(&raster, &k, &Pose::identity(), &solids, &behind)[centre];
        assert!(a[0] > b[0] + 50, "{a:?} vs {b:?}");
        // Facing away leaves the ambient part only: 0.2 of the albedo in linear light.
        let expected = linear_to_srgb(0.2 * srgb_to_linear_table()[200]);
        assert_eq!(b[0], expected);
    }
}
