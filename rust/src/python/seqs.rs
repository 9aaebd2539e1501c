//! Symbol sequences read from the Python forms pts accepts — `str`, `bytes`, 1-D numpy arrays
//! of any integer dtype, lists and tuples of ints, `Encoding`s — in Rust, with no Python call
//! for these forms. Anything else, and every input these checks refuse (a negative symbol, a
//! float, a 2-D array, …), goes to `pts._validate.as_symbols`, whose rules and error
//! messages are the reference: it either raises or returns the int64 array to use.

use std::collections::HashMap;

use numpy::{PyArray1, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::ffi;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBytes, PyList, PyString, PyTuple};

/// One sequence, in the narrowest form that holds its symbols.
pub(super) enum Seq {
    /// Every symbol below 256 (ASCII text, PTS codes).
    Bytes(Vec<u8>),
    /// Every symbol below 2³².
    Codes(Vec<u32>),
    /// Some symbol ≥ 2³² (remapped jointly with the other sequences before the LCS).
    Wide(Vec<i64>),
}

/// Sequences in one form for the kernels.
pub(super) enum Joint {
    /// All bytes.
    Bytes(Vec<Vec<u8>>),
    /// All `u32` codes (wide symbols remapped to dense codes, jointly: LCS only compares
    /// symbols for equality).
    Codes(Vec<Vec<u32>>),
}

/// `pts._validate.as_symbols`, imported once.
static AS_SYMBOLS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// The sequence `obj` (its error messages name it `name`).
pub(super) fn read(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Seq> {
    if let Some(s) = fast(obj)? {
        return Ok(s);
    }
    let py = obj.py();
    let f = AS_SYMBOLS.get_or_try_init(py, || {
        py.import("pts._validate")
            .and_then(|m| m.getattr("as_symbols"))
            .map(Bound::unbind)
    })?;
    let arr = f.bind(py).call1((obj, name))?;
    let arr = arr.cast::<PyArray1<i64>>()?;
    let ro = arr.try_readonly()?;
    // as_symbols accepted it, so there is no negative symbol.
    from_values(ro.as_array().iter().copied())
        .ok_or_else(|| PyValueError::new_err(format!("{name}: symbols must be >= 0")))
}

/// The elements of a C-contiguous 1-D int64 array (the form of `Encoding.codes`), borrowed.
///
/// # Safety
/// The caller reads the slice while holding the GIL and running no Python code (nothing else
/// may write the array meanwhile), and drops it before either changes.
pub(super) unsafe fn int64_slice<'a>(obj: &'a Bound<'_, PyAny>) -> Option<&'a [i64]> {
    let a = obj.cast::<PyArray1<i64>>().ok()?;
    // SAFETY: as the caller promises.
    unsafe { a.as_slice() }.ok()
}

/// The forms read without Python; `None` for the reference path.
fn fast(obj: &Bound<'_, PyAny>) -> PyResult<Option<Seq>> {
    if let Ok(s) = obj.cast::<PyString>() {
        // A lone surrogate has no UTF-8: the reference path reads its code points.
        let Ok(s) = s.to_str() else { return Ok(None) };
        return Ok(Some(if s.is_ascii() {
            Seq::Bytes(s.as_bytes().to_vec())
        } else {
            Seq::Codes(s.chars().map(u32::from).collect())
        }));
    }
    if let Ok(a) = obj.cast::<PyUntypedArray>() {
        return Ok(array(a));
    }
    if let Ok(l) = obj.cast_exact::<PyList>() {
        return Ok(ints(obj, l.len(), false));
    }
    if let Ok(t) = obj.cast_exact::<PyTuple>() {
        return Ok(ints(obj, t.len(), true));
    }
    if let Ok(b) = obj.cast_exact::<PyBytes>() {
        return Ok(Some(Seq::Bytes(b.as_bytes().to_vec())));
    }
    // An Encoding (anything with `codes`): its codes, if they are an integer array.
    match obj.getattr(pyo3::intern!(obj.py(), "codes")) {
        Ok(codes) if !codes.is_none() => match codes.cast::<PyUntypedArray>() {
            Ok(a) => Ok(array(a)),
            Err(_) => Ok(None),
        },
        _ => Ok(None),
    }
}

/// A 1-D integer array of native byte order, read; `None` otherwise (or if it holds a
/// negative symbol).
fn array(a: &Bound<'_, PyUntypedArray>) -> Option<Seq> {
    if a.ndim() != 1 {
        return None;
    }
    let dt = a.dtype();
    macro_rules! typed {
        ($t:ty) => {{
            let a = a.cast::<PyArray1<$t>>().ok()?;
            // SAFETY: the elements are copied right here with the GIL held and no Python code
            // running, so nothing writes the array meanwhile; pts never takes a mutable view.
            // (numpy's borrow tracking would cost a third of a short comparison.)
            match unsafe { a.as_slice() } {
                Ok(s) => values(s),
                // SAFETY: as above.
                Err(_) => values(&unsafe { a.as_array() }.iter().copied().collect::<Vec<$t>>()),
            }
        }};
    }
    match (dt.kind(), dt.itemsize()) {
        (b'i', 8) => typed!(i64),
        (b'i', 4) => typed!(i32),
        (b'i', 2) => typed!(i16),
        (b'i', 1) => typed!(i8),
        (b'u', 8) => typed!(u64),
        (b'u', 4) => typed!(u32),
        (b'u', 2) => typed!(u16),
        (b'u', 1) => {
            let a = a.cast::<PyArray1<u8>>().ok()?;
            // SAFETY: as in `typed!`.
            Some(Seq::Bytes(match unsafe { a.as_slice() } {
                Ok(s) => s.to_vec(),
                // SAFETY: as above.
                Err(_) => unsafe { a.as_array() }.iter().copied().collect(),
            }))
        }
        _ => None,
    }
}

/// Integer element types of arrays.
trait Int: Copy {
    /// The value as `i64` (wrapping: check [`Int::fits`] first).
    fn widen(self) -> i64;
    /// True if every value of `s` is within `i64`.
    fn fits(_s: &[Self]) -> bool {
        true
    }
}

macro_rules! int_impl {
    ($($t:ty),*) => {$(
        impl Int for $t {
            #[inline(always)]
            fn widen(self) -> i64 {
                self as i64
            }
        }
    )*};
}
int_impl!(i64, i32, i16, i8, u32, u16);

impl Int for u64 {
    #[inline(always)]
    fn widen(self) -> i64 {
        self as i64
    }
    fn fits(s: &[Self]) -> bool {
        s.iter().fold(0u64, |m, &v| m.max(v)) <= i64::MAX as u64
    }
}

/// A slice of integers as a [`Seq`]; `None` if a value is negative or beyond `i64`.
fn values<T: Int>(s: &[T]) -> Option<Seq> {
    if !T::fits(s) {
        return None;
    }
    // Range first (a fold that vectorises), then the copy in the narrowest type.
    let (lo, hi) = s.iter().fold((0i64, 0i64), |(lo, hi), &v| {
        let v = v.widen();
        (lo.min(v), hi.max(v))
    });
    if lo < 0 {
        return None;
    }
    Some(if hi < 256 {
        Seq::Bytes(s.iter().map(|&v| v.widen() as u8).collect())
    } else if hi <= i64::from(u32::MAX) {
        Seq::Codes(s.iter().map(|&v| v.widen() as u32).collect())
    } else {
        Seq::Wide(s.iter().map(|&v| v.widen()).collect())
    })
}

/// Non-negative `i64` values as a [`Seq`]; `None` if one is negative.
fn from_values(it: impl Iterator<Item = i64>) -> Option<Seq> {
    values(&it.collect::<Vec<i64>>())
}

/// Where CPython keeps its cached small ints 0..=255 (one statically allocated object each, in
/// one array): the address of 0 and log2 of the distance between consecutive ones (a power of
/// two: 32 bytes in 3.11–3.14), checked once against `PyLong_FromLongLong` for every value;
/// `None` where they are not laid out so (another interpreter), and every item is then read
/// through the C API.
fn small_int_array(py: Python<'_>) -> Option<(usize, u32)> {
    // PyOnceLock, not OnceLock: the probe allocates, which may run the GC and so Python code
    // that lets another thread in; a plain OnceLock could then block that thread holding the GIL.
    static SMALL: PyOnceLock<Option<(usize, u32)>> = PyOnceLock::new();
    *SMALL.get_or_init(py, || {
        // SAFETY: called with the GIL held (from the readers below); each new reference is
        // released at once. Small ints live as long as the interpreter (immortal from 3.12,
        // static in 3.11), so their addresses stay theirs.
        let addr = |v: i64| unsafe {
            let o = ffi::PyLong_FromLongLong(v);
            if o.is_null() {
                ffi::PyErr_Clear();
                return None;
            }
            ffi::Py_DecRef(o);
            Some(o as usize)
        };
        let base = addr(0)?;
        let stride = addr(1)?.checked_sub(base).filter(|d| d.is_power_of_two())?;
        (2..256)
            .all(|v| addr(v) == Some(base + v as usize * stride))
            .then_some((base, stride.trailing_zeros()))
    })
}

/// The head of a CPython list: the variable-size object header, then the item array.
#[repr(C)]
struct ListHead {
    head: ffi::PyVarObject,
    ob_item: *mut *mut ffi::PyObject,
}

/// The head of a CPython tuple: the variable-size object header, the items inline after it.
#[repr(C)]
struct TupleHead {
    head: ffi::PyVarObject,
    ob_item: [*mut ffi::PyObject; 0],
}

/// Whether exact lists, and exact tuples, have the layout of [`ListHead`] and [`TupleHead`]
/// (lists: every CPython that loads an abi3 module; tuples: 3.11–3.13, 3.14 caches a hash
/// before the items), checked once on a probe list and tuple against `PyList_GetItem` /
/// `PyTuple_GetItem`. Where it holds, the readers take the items straight from the item
/// arrays (`PyList_GET_ITEM`, which the limited API does not offer, is that read; the call
/// was two thirds of reading a short list); elsewhere every item goes through the API call.
fn raw_items(py: Python<'_>) -> (bool, bool) {
    // PyOnceLock: as in `small_int_array`.
    static RAW: PyOnceLock<(bool, bool)> = PyOnceLock::new();
    // SAFETY: called with the GIL held (from `small_ints`); the probe objects are new
    // references, released before returning. The raw reads touch the list only after its
    // header says 3 items and 3 allocated, at the offsets every layout of these types uses.
    *RAW.get_or_init(py, || unsafe {
        let items: Vec<*mut ffi::PyObject> = (0..3)
            .map(|i| ffi::PyLong_FromLongLong(7_000_001 + i))
            .collect();
        let (l, t) = (ffi::PyList_New(3), ffi::PyTuple_New(3));
        let mut ok = (false, false);
        if !l.is_null() && !t.is_null() && items.iter().all(|o| !o.is_null()) {
            for (i, &o) in items.iter().enumerate() {
                ffi::Py_IncRef(o);
                ffi::PyList_SetItem(l, i as ffi::Py_ssize_t, o);
                ffi::Py_IncRef(o);
                ffi::PyTuple_SetItem(t, i as ffi::Py_ssize_t, o);
            }
            let lh = l.cast::<ListHead>();
            let th = t.cast::<TupleHead>();
            // `allocated` follows `ob_item` in CPython's list.
            let allocated = *(std::ptr::addr_of!((*lh).ob_item)
                .add(1)
                .cast::<ffi::Py_ssize_t>());
            ok.0 = (*lh).head.ob_size == 3
                && allocated >= 3
                && (0..3).all(|i| {
                    let api = ffi::PyList_GetItem(l, i as ffi::Py_ssize_t);
                    api == items[i] && *(*lh).ob_item.add(i) == api
                });
            let inline = std::ptr::addr_of!((*th).ob_item).cast::<*mut ffi::PyObject>();
            ok.1 = (*th).head.ob_size == 3
                && (0..3).all(|i| {
                    let api = ffi::PyTuple_GetItem(t, i as ffi::Py_ssize_t);
                    api == items[i] && *inline.add(i) == api
                });
        }
        ffi::PyErr_Clear();
        for o in [l, t].into_iter().chain(items) {
            if !o.is_null() {
                ffi::Py_DecRef(o);
            }
        }
        ok
    })
}

/// The items of the list (`tuple` false) or tuple `seq` of `n` items into `out` (`n` bytes),
/// if every item is an exact `int` in 0..=255; false otherwise (nothing raised). The cached
/// small ints are recognised by address ([`small_int_array`]): one subtraction per item, no
/// C API call (the items read from the item array, [`raw_items`]); other ints go through
/// `PyLong_AsLongLongAndOverflow`.
///
/// # Safety
/// The GIL is held and `seq` is a live exact list (tuple) of at least `n` items; nothing here
/// runs Python code, so it cannot change meanwhile.
pub(super) unsafe fn small_ints(
    py: Python<'_>,
    seq: *mut ffi::PyObject,
    tuple: bool,
    out: &mut [u8],
) -> bool {
    // No array: an empty span, every item through the C API.
    let (base, shift, span) = match small_int_array(py) {
        Some((base, shift)) => (base, shift, 256usize << shift),
        None => (0, 0, 0),
    };
    let low = (1usize << shift) - 1;
    let (raw_list, raw_tuple) = raw_items(py);
    let raw: *const *mut ffi::PyObject = if tuple && raw_tuple {
        // SAFETY: `seq` is a tuple of the layout `raw_items` checked.
        unsafe { std::ptr::addr_of!((*seq.cast::<TupleHead>()).ob_item).cast() }
    } else if !tuple && raw_list {
        // SAFETY: `seq` is a list of the layout `raw_items` checked.
        unsafe { (*seq.cast::<ListHead>()).ob_item }
    } else {
        std::ptr::null()
    };
    for (i, d) in out.iter_mut().enumerate() {
        // SAFETY: as the caller promises; `raw` (when set) holds the `n` items; the borrowed
        // item is used at once.
        let o = unsafe {
            if !raw.is_null() {
                *raw.add(i)
            } else if tuple {
                ffi::PyTuple_GetItem(seq, i as ffi::Py_ssize_t)
            } else {
                ffi::PyList_GetItem(seq, i as ffi::Py_ssize_t)
            }
        };
        let off = (o as usize).wrapping_sub(base);
        if off < span && off & low == 0 {
            *d = (off >> shift) as u8;
            continue;
        }
        // SAFETY: as above.
        match unsafe { exact_int(o) } {
            Some(x @ 0..=255) => *d = x as u8,
            _ => return false,
        }
    }
    true
}

/// The value of `o` if it is an exact `int` within `i64`.
///
/// # Safety
/// The GIL is held; `o` is null (an index error, which is cleared) or a live object.
#[inline]
unsafe fn exact_int(o: *mut ffi::PyObject) -> Option<i64> {
    // SAFETY: as the caller promises.
    unsafe {
        if o.is_null() {
            ffi::PyErr_Clear();
            return None;
        }
        if ffi::PyLong_CheckExact(o) == 0 {
            return None;
        }
        let mut overflow = 0;
        let x = ffi::PyLong_AsLongLongAndOverflow(o, &mut overflow);
        (overflow == 0).then_some(x)
    }
}

/// The items of a list (`tuple` false) or tuple, if they are all exact `int`s within `i64`
/// (not `bool`, not numpy scalars); `None` otherwise. Small symbols (0..=255) are read in one
/// pass into bytes ([`small_ints`]); the rest through raw API calls (about a third of the cost
/// of PyO3's per-item extraction).
fn ints(seq: &Bound<'_, PyAny>, n: usize, tuple: bool) -> Option<Seq> {
    let mut bytes = vec![0u8; n];
    // SAFETY: the GIL is held and `seq` is a live exact list (tuple) of `n` items.
    if unsafe { small_ints(seq.py(), seq.as_ptr(), tuple, &mut bytes) } {
        return Some(Seq::Bytes(bytes));
    }
    let mut v = Vec::with_capacity(n);
    for i in 0..n {
        // SAFETY: the GIL is held, `seq` is a live list (tuple) of at least `n` items (nothing
        // runs Python code here, so it cannot shrink), and the borrowed item is used at once.
        let x = unsafe {
            exact_int(if tuple {
                ffi::PyTuple_GetItem(seq.as_ptr(), i as ffi::Py_ssize_t)
            } else {
                ffi::PyList_GetItem(seq.as_ptr(), i as ffi::Py_ssize_t)
            })
        }?;
        v.push(x);
    }
    values(&v)
}

/// The sequences in one form: bytes if all are, else `u32` codes, remapping every sequence
/// jointly where some symbol is ≥ 2³².
pub(super) fn joint(seqs: Vec<Seq>) -> Joint {
    if seqs.iter().all(|s| matches!(s, Seq::Bytes(_))) {
        return Joint::Bytes(
            seqs.into_iter()
                .map(|s| match s {
                    Seq::Bytes(b) => b,
                    _ => Vec::new(),
                })
                .collect(),
        );
    }
    if !seqs.iter().any(|s| matches!(s, Seq::Wide(_))) {
        return Joint::Codes(
            seqs.into_iter()
                .map(|s| match s {
                    Seq::Bytes(b) => b.into_iter().map(u32::from).collect(),
                    Seq::Codes(c) => c,
                    Seq::Wide(_) => Vec::new(),
                })
                .collect(),
        );
    }
    let mut ids: HashMap<i64, u32> = HashMap::new();
    let mut id = |sym: i64| {
        let n = ids.len() as u32;
        *ids.entry(sym).or_insert(n)
    };
    Joint::Codes(
        seqs.into_iter()
            .map(|s| match s {
                Seq::Bytes(b) => b.into_iter().map(|c| id(i64::from(c))).collect(),
                Seq::Codes(c) => c.into_iter().map(|c| id(i64::from(c))).collect(),
                Seq::Wide(w) => w.into_iter().map(&mut id).collect(),
            })
            .collect(),
    )
}
