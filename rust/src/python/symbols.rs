//! Integer symbol sequences from Python as dense `u32` codes for the LCS core.

use numpy::PyReadonlyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Original symbol of each dense code, when symbols had to be remapped.
pub(super) type Inverse = Option<Vec<i64>>;

/// Integer symbol sequences as dense `u32` codes. Symbols must be >= 0; when some exceed
/// `u32::MAX` all sequences are remapped jointly (LCS only compares symbols for equality) and
/// the inverse map is returned so a subsequence can be translated back.
pub(super) fn symbol_sets(
    seqs: &[&PyReadonlyArray1<'_, i64>],
    names: &dyn Fn(usize) -> String,
) -> PyResult<(Vec<Vec<u32>>, Inverse)> {
    let mut needs_remap = false;
    for (i, s) in seqs.iter().enumerate() {
        for &v in s.as_array().iter() {
            if v < 0 {
                return Err(PyValueError::new_err(format!(
                    "{}: symbols must be >= 0, got {v}",
                    names(i)
                )));
            }
            needs_remap |= v > u32::MAX as i64;
        }
    }
    if !needs_remap {
        let out = seqs
            .iter()
            .map(|s| s.as_array().iter().map(|&v| v as u32).collect())
            .collect();
        return Ok((out, None));
    }
    let mut ids: std::collections::HashMap<i64, u32> = std::collections::HashMap::new();
    let mut inverse: Vec<i64> = Vec::new();
    let mut out = Vec::with_capacity(seqs.len());
    for s in seqs {
        let mut v = Vec::with_capacity(s.as_array().len());
        for &sym in s.as_array().iter() {
            let id = *ids.entry(sym).or_insert_with(|| {
                inverse.push(sym);
                (inverse.len() - 1) as u32
            });
            v.push(id);
        }
        out.push(v);
    }
    Ok((out, Some(inverse)))
}

pub(super) fn symbol_pair(
    a: &PyReadonlyArray1<'_, i64>,
    b: &PyReadonlyArray1<'_, i64>,
    names: [&str; 2],
) -> PyResult<(Vec<u32>, Vec<u32>, Inverse)> {
    let (mut v, inv) = symbol_sets(&[a, b], &|i| names[i].to_string())?;
    let b = v.pop().unwrap_or_default();
    let a = v.pop().unwrap_or_default();
    Ok((a, b, inv))
}

/// One sequence followed by a list, remapped jointly; returns (first, rest).
pub(super) fn symbol_head_and_list(
    a: &PyReadonlyArray1<'_, i64>,
    seqs: &[PyReadonlyArray1<'_, i64>],
    head: &str,
    list: &str,
) -> PyResult<(Vec<u32>, Vec<Vec<u32>>)> {
    let mut all: Vec<&PyReadonlyArray1<'_, i64>> = vec![a];
    all.extend(seqs.iter());
    let (mut v, _) = symbol_sets(&all, &|i| {
        if i == 0 {
            head.to_string()
        } else {
            format!("{list}[{}]", i - 1)
        }
    })?;
    let rest = v.split_off(1);
    Ok((v.pop().unwrap_or_default(), rest))
}

pub(super) fn symbol_lists(
    seqs: &[PyReadonlyArray1<'_, i64>],
    what: &str,
) -> PyResult<Vec<Vec<u32>>> {
    let refs: Vec<&PyReadonlyArray1<'_, i64>> = seqs.iter().collect();
    Ok(symbol_sets(&refs, &|i| format!("{what}[{i}]"))?.0)
}

pub(super) fn as_refs<T>(v: &[Vec<T>]) -> Vec<&[T]> {
    v.iter().map(|s| s.as_slice()).collect()
}
