//! numpy in and out. Arrays of float64 or float32 are read where they lie, and so are lists and
//! tuples of float64 arrays of one shape (OpenCV's form: a list of 3×3 and one of 3×1); anything
//! else array-like is turned into one float64 array by numpy first, so an input is copied at most
//! once before it becomes poses. Reading a list through numpy's typed, borrow-checked arrays cost
//! more than numpy stacking it (≈13 µs at 20 stations); reading each item's buffer by its strides
//! costs about 2 µs.

use crate::errors::bad_array;
use handeye::Transform;
use nalgebra::{Matrix3, Matrix4, Rotation3, Vector3};
use numpy::ndarray::{Array2, Array3, ArrayViewD, Ix1, Ix2, Ix3, IxDyn};
use numpy::{
    Element, IntoPyArray, PyArray2, PyArray3, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// An element of an array by its index, as f64.
type Reader<'a> = Box<dyn Fn(&[usize]) -> f64 + 'a>;

/// A reader of a view's elements by index, as f64: through a view of fixed dimension where it has
/// one to three axes (indexing a dynamic one costs more than the rest of a call).
fn reader<'a, T: Copy + Into<f64> + 'a>(view: ArrayViewD<'a, T>) -> Reader<'a> {
    match view.ndim() {
        1 => match view.into_dimensionality::<Ix1>() {
            Ok(v) => Box::new(move |i| v[i[0]].into()),
            Err(_) => Box::new(|_| f64::NAN),
        },
        2 => match view.into_dimensionality::<Ix2>() {
            Ok(v) => Box::new(move |i| v[[i[0], i[1]]].into()),
            Err(_) => Box::new(|_| f64::NAN),
        },
        3 => match view.into_dimensionality::<Ix3>() {
            Ok(v) => Box::new(move |i| v[[i[0], i[1], i[2]]].into()),
            Err(_) => Box::new(|_| f64::NAN),
        },
        _ => Box::new(move |i| view[IxDyn(i)].into()),
    }
}

/// Calls `f` with the shape of `obj` and a reader of its elements (as f64) by index.
fn with_numbers<R>(
    obj: &Bound<'_, PyAny>,
    what: &str,
    f: impl Fn(&[usize], &dyn Fn(&[usize]) -> f64) -> PyResult<R>,
) -> PyResult<R> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        let a = a.readonly();
        let view = a.as_array();
        let shape = view.shape().to_vec();
        return f(&shape, &reader(view));
    }
    if let Ok(a) = obj.cast::<PyArrayDyn<f32>>() {
        let a = a.readonly();
        let view = a.as_array();
        let shape = view.shape().to_vec();
        return f(&shape, &reader(view));
    }
    if let Some(items) = ListOfDoubles::of(obj) {
        return f(&items.shape, &|i| items.at(i));
    }
    let py = obj.py();
    let numpy = py.import("numpy")?;
    // As numpy reads it, first: a complex (or boolean, or object) array would be cast to float64
    // with at most a warning, the imaginary parts dropped.
    let as_is = numpy
        .call_method1("asarray", (obj,))
        .map_err(|e| bad_array(format!("{what}: not an array of numbers ({e})")))?;
    let kind: String = as_is.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dtype = as_is.getattr("dtype")?.str()?.to_string();
        let what_it_is = if kind == "c" { "real numbers" } else { "numbers" };
        return Err(bad_array(format!(
            "{what}: not an array of {what_it_is} (its dtype is {dtype})"
        )));
    }
    let converted = numpy
        .call_method1("asarray", (as_is, "float64"))
        .map_err(|e| bad_array(format!("{what}: not an array of numbers ({e})")))?;
    let a = converted
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| bad_array(format!("{what}: not an array of numbers")))?
        .readonly();
    let view = a.as_array();
    let shape = view.shape().to_vec();
    f(&shape, &reader(view))
}

/// A list or tuple of native float64 numpy arrays, each of one to two axes and all of one shape,
/// read in place.
struct ListOfDoubles<'py> {
    /// The list's length, then each item's shape.
    shape: Vec<usize>,
    /// Each item's first byte and its strides in bytes, kept alive by `_items`.
    raw: Vec<(*const u8, [isize; 2])>,
    _items: Vec<Bound<'py, PyUntypedArray>>,
}

impl<'py> ListOfDoubles<'py> {
    fn of(obj: &Bound<'py, PyAny>) -> Option<Self> {
        let items: Vec<Bound<'py, PyAny>> = if let Ok(list) = obj.cast::<PyList>() {
            list.iter().collect()
        } else if let Ok(tuple) = obj.cast::<PyTuple>() {
            tuple.iter().collect()
        } else {
            return None;
        };
        let mut arrays = Vec::with_capacity(items.len());
        let mut raw = Vec::with_capacity(items.len());
        let mut item_shape: Option<Vec<usize>> = None;
        let double = f64::get_dtype(obj.py()).num();
        for item in items {
            let array = item.cast_into::<PyUntypedArray>().ok()?;
            let dtype = array.dtype();
            if dtype.num() != double
                || dtype.is_native_byteorder() == Some(false)
                || !(1..=2).contains(&array.ndim())
                || !array.is_aligned()
            {
                return None;
            }
            match &item_shape {
                Some(shape) if shape.as_slice() != array.shape() => return None,
                Some(_) => {}
                None => item_shape = Some(array.shape().to_vec()),
            }
            let strides = array.strides();
            // SAFETY: the pointer is the array's own data field, read while the GIL is held.
            #[allow(unsafe_code)]
            let data = unsafe { (*array.as_array_ptr()).fields.data as *const u8 };
            raw.push((data, [strides[0], strides.get(1).copied().unwrap_or(0)]));
            arrays.push(array);
        }
        let mut shape = vec![raw.len()];
        shape.extend(item_shape.unwrap_or_default());
        Some(Self {
            shape,
            raw,
            _items: arrays,
        })
    }

    /// The element at `index` (the item, then its indices); NaN for an index outside `shape`, which
    /// the callers' non-finite check then refuses.
    #[allow(unsafe_code)]
    fn at(&self, index: &[usize]) -> f64 {
        // The bound that makes the read below sound is checked here, not left to the callers.
        if index.len() != self.shape.len() || index.iter().zip(&self.shape).any(|(i, n)| i >= n) {
            return f64::NAN;
        }
        let (data, strides) = self.raw[index[0]];
        let offset: isize = index[1..]
            .iter()
            .zip(strides)
            .map(|(&i, stride)| i as isize * stride)
            .sum();
        // SAFETY: the items are aligned native float64 arrays held alive by `_items`; the index was
        // checked within their shape above, so the offset from their strides lands on one of their
        // elements; no
        // Python code runs while they are read, so nothing frees or resizes them.
        unsafe { data.offset(offset).cast::<f64>().read() }
    }
}

/// N rotations: 3×3 matrices (N, 3, 3), or rotation vectors (N, 3, 1), (N, 1, 3) or (N, 3), as
/// `cv2.Rodrigues` reads them.
pub(crate) fn rotations(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Matrix3<f64>>> {
    with_numbers(obj, what, |shape, at| match shape {
        [n, 3, 3] => Ok((0..*n).map(|k| Matrix3::from_fn(|i, j| at(&[k, i, j]))).collect()),
        [n, 3, 1] => Ok((0..*n)
            .map(|k| rodrigues(Vector3::from_fn(|i, _| at(&[k, i, 0]))))
            .collect()),
        [n, 1, 3] => Ok((0..*n)
            .map(|k| rodrigues(Vector3::from_fn(|i, _| at(&[k, 0, i]))))
            .collect()),
        [n, 3] => Ok((0..*n)
            .map(|k| rodrigues(Vector3::from_fn(|i, _| at(&[k, i]))))
            .collect()),
        _ => Err(bad_array(format!(
            "{what}: expected N rotation matrices (N, 3, 3) or N rotation vectors (N, 3, 1), (N, 1, 3) or (N, 3); \
             got shape {shape:?}"
        ))),
    })
}

/// A rotation vector's matrix; a non-finite vector gives a non-finite matrix, which the calibration
/// names.
fn rodrigues(v: Vector3<f64>) -> Matrix3<f64> {
    if !v.iter().all(|x| x.is_finite()) {
        return Matrix3::from_element(f64::NAN);
    }
    *Rotation3::from_scaled_axis(v).matrix()
}

/// N translations: (N, 3, 1), (N, 1, 3) or (N, 3).
pub(crate) fn translations(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Vector3<f64>>> {
    with_numbers(obj, what, |shape, at| match shape {
        [n, 3, 1] => Ok((0..*n).map(|k| Vector3::from_fn(|i, _| at(&[k, i, 0]))).collect()),
        [n, 1, 3] => Ok((0..*n).map(|k| Vector3::from_fn(|i, _| at(&[k, 0, i]))).collect()),
        [n, 3] => Ok((0..*n).map(|k| Vector3::from_fn(|i, _| at(&[k, i]))).collect()),
        _ => Err(bad_array(format!(
            "{what}: expected N translations (N, 3, 1), (N, 1, 3) or (N, 3); got shape {shape:?}"
        ))),
    })
}

/// One homogeneous 4×4 pose: a rotation that is one, finite, bottom row (0, 0, 0, 1).
pub(crate) fn single_pose(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Transform> {
    let m = with_numbers(obj, what, |shape, at| match shape {
        [4, 4] => Ok(Matrix4::from_fn(|i, j| at(&[i, j]))),
        _ => Err(bad_array(format!("{what}: expected a 4×4 pose; got shape {shape:?}"))),
    })?;
    if !m.iter().all(|v| v.is_finite()) {
        return Err(bad_array(format!("{what} contains a non-finite number")));
    }
    if [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]] != [0.0, 0.0, 0.0, 1.0] {
        return Err(bad_array(format!("{what}: the bottom row is not [0, 0, 0, 1]")));
    }
    let t: Vector3<f64> = m.fixed_view::<3, 1>(0, 3).into_owned();
    if t.amax() > handeye::MAX_TRANSLATION_M {
        return Err(bad_array(format!(
            "{what}: the translation is beyond 1000 km: it is in metres"
        )));
    }
    Transform::checked(m.fixed_view::<3, 3>(0, 0).into_owned(), t).map_err(|e| bad_array(format!("{what}: {e}")))
}

/// Points in metres: one (3,) or N (N, 3), each checked as the command line's `--at` is.
pub(crate) fn points(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Vector3<f64>>> {
    let raw: Vec<[f64; 3]> = with_numbers(obj, what, |shape, at| match shape {
        [3] => Ok(vec![[at(&[0]), at(&[1]), at(&[2])]]),
        [n, 3] => Ok((0..*n).map(|k| [at(&[k, 0]), at(&[k, 1]), at(&[k, 2])]).collect()),
        _ => Err(bad_array(format!(
            "{what}: expected a point (3,) or N points (N, 3), metres; got shape {shape:?}"
        ))),
    })?;
    raw.iter()
        .enumerate()
        .map(|(k, p)| handeye_request::checked_work_point(&format!("{what}[{k}]"), *p).map_err(crate::errors::refused))
        .collect()
}

/// Poses from OpenCV's separate rotations and translations, the two of the same length.
pub(crate) fn poses_rt(
    r: &Bound<'_, PyAny>,
    t: &Bound<'_, PyAny>,
    r_name: &str,
    t_name: &str,
) -> PyResult<Vec<Transform>> {
    let (rs, ts) = (rotations(r, r_name)?, translations(t, t_name)?);
    if rs.len() != ts.len() {
        return Err(bad_array(format!(
            "{r_name} has {} rotations and {t_name} {} translations",
            rs.len(),
            ts.len()
        )));
    }
    // Named here, where the rotations and the translations are still apart: a 4×4 pose no longer
    // tells which argument a NaN came from.
    for (k, (r, t)) in rs.iter().zip(&ts).enumerate() {
        if !r.iter().all(|v| v.is_finite()) {
            return Err(bad_array(format!("{r_name}[{k}] contains a non-finite number")));
        }
        if !t.iter().all(|v| v.is_finite()) {
            return Err(bad_array(format!("{t_name}[{k}] contains a non-finite number")));
        }
    }
    Ok(rs.into_iter().zip(ts).map(|(r, t)| Transform::new(r, t)).collect())
}

/// N homogeneous 4×4 poses (N, 4, 4), bottom rows (0, 0, 0, 1).
pub(crate) fn poses(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Transform>> {
    with_numbers(obj, what, |shape, at| {
        let [n, 4, 4] = shape else {
            return Err(bad_array(format!(
                "{what}: expected N 4×4 poses, shape (N, 4, 4); got shape {shape:?}"
            )));
        };
        (0..*n)
            .map(|k| {
                let m = Matrix4::from_fn(|i, j| at(&[k, i, j]));
                let bottom = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
                // NaN anywhere is the calibration's to name; a wrong bottom row is a different matrix.
                if bottom.iter().all(|v| v.is_finite()) && bottom != [0.0, 0.0, 0.0, 1.0] {
                    return Err(bad_array(format!(
                        "{what}[{k}]: the bottom row is {bottom:?}, not [0, 0, 0, 1]"
                    )));
                }
                Ok(Transform::new(
                    m.fixed_view::<3, 3>(0, 0).into_owned(),
                    m.fixed_view::<3, 1>(0, 3).into_owned(),
                ))
            })
            .collect()
    })
}

/// A 3×3 array.
pub(crate) fn matrix3<'py>(py: Python<'py>, m: &Matrix3<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((3, 3), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A 3×1 array, as OpenCV returns translations.
pub(crate) fn column3<'py>(py: Python<'py>, v: &Vector3<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((3, 1), |(i, _)| v[i]).into_pyarray(py)
}

/// A 4×4 array.
pub(crate) fn matrix4<'py>(py: Python<'py>, t: &Transform) -> Bound<'py, PyArray2<f64>> {
    let m = t.to_matrix();
    Array2::from_shape_fn((4, 4), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// An (N, 4, 4) array.
pub(crate) fn stack4<'py>(py: Python<'py>, ts: &[Transform]) -> Bound<'py, PyArray3<f64>> {
    let ms: Vec<Matrix4<f64>> = ts.iter().map(Transform::to_matrix).collect();
    Array3::from_shape_fn((ms.len(), 4, 4), |(k, i, j)| ms[k][(i, j)]).into_pyarray(py)
}

/// Joint values: (N, n) for N stations of n joints, or (n,) for one; with whether it was one.
pub(crate) fn joint_rows(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<Vec<f64>>, bool)> {
    with_numbers(obj, what, |shape, at| match *shape {
        [n] => Ok((vec![(0..n).map(|j| at(&[j])).collect()], true)),
        [m, n] => Ok(((0..m).map(|k| (0..n).map(|j| at(&[k, j])).collect()).collect(), false)),
        _ => Err(bad_array(format!(
            "{what}: expected joint values of shape (N, joints) or (joints,); got shape {shape:?}"
        ))),
    })
}

/// A camera as Python gets it: `camera_matrix` (3×3), `dist_coeffs` (k1 k2 p1 p2 k3), `width`,
/// `height`.
pub(crate) fn camera_dict<'py>(py: Python<'py>, camera: &handeye_vision::Camera) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let k = Matrix3::from_row_slice(&camera.matrix());
    d.set_item("camera_matrix", matrix3(py, &k))?;
    d.set_item("dist_coeffs", numpy::PyArray1::from_slice(py, &camera.distortion))?;
    d.set_item("width", camera.width)?;
    d.set_item("height", camera.height)?;
    Ok(d)
}
