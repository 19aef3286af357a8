//! Zero-filled per-pixel vectors of points and normals, straight from the allocator.
//!
//! A frame's cloud holds a point and a normal per pixel (7 MB each at 640 × 480) of which only
//! the measured (points) or valid (normals) pixels are written. `vec![Vector3::zeros(); n]`
//! writes every element (the standard library cannot know that nalgebra's zero is all zero
//! bits), so every page of the fresh buffer is touched, and a page's first touch is a page
//! fault: on a frame that sees little, most of the preparation's time. A zeroed allocation
//! leaves the pages to the operating system, which zeroes them on first touch only, so the
//! pixels that are never written cost nothing. The values are the same either way.

use std::alloc::{Layout, alloc_zeroed, handle_alloc_error};

use tightpack_workcell::nalgebra::{Point3, Vector3};

/// `n` zero vectors (`Vector3::zeros()`).
pub(crate) fn zero_vectors(n: usize) -> Vec<Vector3<f64>> {
    // SAFETY: a `Vector3<f64>` is three `f64` in a `repr(C)` array storage; all zero bytes
    // are the zero vector.
    unsafe { zeroed(n) }
}

/// `n` points at the origin (`Point3::origin()`).
pub(crate) fn origin_points(n: usize) -> Vec<Point3<f64>> {
    // SAFETY: a `Point3<f64>` is a `repr(C)` wrapper of a `Vector3<f64>`; all zero bytes are
    // the origin.
    unsafe { zeroed(n) }
}

/// A vector of `n` values of `T` whose bytes are all zero.
///
/// # Safety
/// All zero bytes must be a valid value of `T`, and `T` must not be zero-sized.
unsafe fn zeroed<T>(n: usize) -> Vec<T> {
    if n == 0 {
        return Vec::new();
    }
    let Ok(layout) = Layout::array::<T>(n) else {
        panic!("a buffer of {n} pixels does not fit in memory");
    };
    // SAFETY: the layout is not zero-sized (n > 0, T is not zero-sized).
    let ptr = unsafe { alloc_zeroed(layout) }.cast::<T>();
    if ptr.is_null() {
        handle_alloc_error(layout);
    }
    // SAFETY: `ptr` was allocated by the global allocator with the layout of `n` values of
    // `T` (the capacity), all `n` of which are initialised (zero bytes are a valid `T`).
    unsafe { Vec::from_raw_parts(ptr, n, n) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeroed_buffers_hold_zeros() {
        assert_eq!(zero_vectors(5), vec![Vector3::zeros(); 5]);
        assert_eq!(origin_points(3), vec![Point3::origin(); 3]);
        assert!(zero_vectors(0).is_empty());
        let mut v = zero_vectors(2);
        v.push(Vector3::x());
        assert_eq!(v.len(), 3);
    }
}
