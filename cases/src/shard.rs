//! Batches split over machines: `--shard i/N` picks the cases of shard `i` of `N`, a
//! deterministic partition of the whole batch (after study expansion) balanced by an
//! estimated cost per case.
//!
//! The partition depends only on the set of cases, never on the order of the inputs:
//! the cases are sorted by name (then file), then dealt out greedily by longest
//! processing time — the most expensive case first, each to the shard with the least
//! estimated work so far (ties: the lower shard index). Every case lands in exactly one
//! shard, and shards `0..N` together are the whole batch.

use crate::batch::CaseInput;

/// Shard `index` of `count` (0-based index, 1 ≤ count ≤ [`MAX_SHARDS`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

/// The largest shard count.
pub const MAX_SHARDS: usize = 10_000;

impl Shard {
    /// Parse `i/N` (as given to `--shard`); an error names `--shard` and the range.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = |why: &str| {
            format!(
                "--shard `{text}`: {why}; expected i/N with 1 <= N <= {MAX_SHARDS} and \
                 0 <= i <= N-1 (0-based)"
            )
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| bad("no `/` between the index and the count"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| bad("the index is not a whole number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("the count is not a whole number"))?;
        if !(1..=MAX_SHARDS).contains(&count) {
            return Err(bad(&format!(
                "the count {count} is outside [1, {MAX_SHARDS}]"
            )));
        }
        if index >= count {
            return Err(bad(&format!(
                "the index {index} is outside [0, {}]",
                count - 1
            )));
        }
        Ok(Shard { index, count })
    }

    /// The shard's summary file name: `summary.shard-<i>-of-<N>.csv`.
    pub fn summary_name(&self) -> String {
        format!("summary.shard-{}-of-{}.csv", self.index, self.count)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Default `time.steps` of a thermal case (as in the case schema).
const THERMAL_STEPS: f64 = 200.0;
/// Default strip mesh: radial × axial element counts.
const STRIP_ELEMENTS: (f64, f64) = (57.0, 2.0);
/// Nodes per Quad8 strip element (about 3 with the shared edge nodes).
const STRIP_NODES_PER_ELEMENT: f64 = 3.0;
/// A typical sector mesh's node count (the shipped sector seeds have 10⁴–10⁵).
const SECTOR_NODES: f64 = 30_000.0;
/// A dynamics case (a few DOFs, thousands of steps): a small fixed cost.
const DYNAMICS_COST: f64 = 1_000.0;

/// The estimated cost of a case, in node·steps: a simple proxy from the case document,
/// used only to balance shards (any positive monotone estimate works).
///
/// - strip2d: `time.steps` × 3 × `mesh.radial_elements` × `mesh.axial_elements`
///   (defaults 200, 57, 2; element sizes instead of counts fall back to the defaults);
/// - sector3d: `time.steps` × 30 000 (a typical sector's nodes);
/// - frame2d, bounce_pitch and anything unreadable: 1 000.
///
/// One function, so that a fuller run-time estimate can replace it.
pub fn case_cost(case: &CaseInput) -> f64 {
    let Ok(doc) = case.doc() else {
        return DYNAMICS_COST;
    };
    let num = |table: &str, key: &str| -> Option<f64> {
        match doc.get(table)?.get(key)? {
            toml::Value::Integer(i) => Some(*i as f64),
            toml::Value::Float(x) => Some(*x),
            _ => None,
        }
    };
    let steps = num("time", "steps").unwrap_or(THERMAL_STEPS).max(1.0);
    match doc.get("model").and_then(toml::Value::as_str) {
        Some("strip2d") => {
            let nr = num("mesh", "radial_elements").unwrap_or(STRIP_ELEMENTS.0);
            let na = num("mesh", "axial_elements").unwrap_or(STRIP_ELEMENTS.1);
            steps * STRIP_NODES_PER_ELEMENT * nr.max(1.0) * na.max(1.0)
        }
        Some("sector3d") => steps * SECTOR_NODES,
        _ => DYNAMICS_COST,
    }
}

/// Which shard each item goes to: greedy longest processing time over `count` shards.
/// `items` are `(name, tiebreak, cost)`; the result is the shard index of each item, in
/// the order given. Items are placed most expensive first (ties by name, then
/// tiebreak), each on the shard with the least cost so far (ties: the lowest index), so
/// the result depends on the set of items, not their order.
pub fn assign(items: &[(String, String, f64)], count: usize) -> Vec<usize> {
    let count = count.max(1);
    let mut order: Vec<usize> = (0..items.len()).collect();
    order.sort_by(|&a, &b| {
        let (na, ta, ca) = &items[a];
        let (nb, tb, cb) = &items[b];
        cb.total_cmp(ca)
            .then_with(|| na.cmp(nb))
            .then_with(|| ta.cmp(tb))
    });
    let mut load = vec![0.0_f64; count];
    let mut shard_of = vec![0; items.len()];
    for k in order {
        let mut best = 0;
        for (s, l) in load.iter().enumerate() {
            if *l < load[best] {
                best = s;
            }
        }
        load[best] += items[k].2.max(0.0);
        shard_of[k] = best;
    }
    shard_of
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_accepts_the_range_and_names_the_flag() {
        assert_eq!(Shard::parse("0/1"), Ok(Shard { index: 0, count: 1 }));
        assert_eq!(
            Shard::parse("9999/10000"),
            Ok(Shard {
                index: 9999,
                count: 10000
            })
        );
        for bad in ["1/1", "0/0", "3", "-1/2", "a/2", "0/10001", "2/2"] {
            let e = Shard::parse(bad).unwrap_err();
            assert!(e.contains("--shard") && e.contains("10000"), "{bad}: {e}");
        }
    }

    /// Every item lands in one shard; the assignment does not depend on the input
    /// order; LPT keeps the largest shard within the largest item of the mean.
    #[test]
    fn assign_is_a_balanced_order_free_partition() {
        let items: Vec<(String, String, f64)> = (0..23)
            .map(|k| {
                (
                    format!("c{k:02}"),
                    String::new(),
                    ((k * 37) % 11 + 1) as f64,
                )
            })
            .collect();
        for n in [1, 2, 3, 7] {
            let a = assign(&items, n);
            assert!(a.iter().all(|&s| s < n));
            let mut rev = items.clone();
            rev.reverse();
            let mut b = assign(&rev, n);
            b.reverse();
            assert_eq!(a, b, "N = {n}");
            let mut load = vec![0.0; n];
            for (k, s) in a.iter().enumerate() {
                load[*s] += items[k].2;
            }
            let total: f64 = items.iter().map(|i| i.2).sum();
            let big = items.iter().map(|i| i.2).fold(0.0, f64::max);
            let max = load.iter().copied().fold(0.0, f64::max);
            assert!(max <= total / n as f64 + big, "N = {n}: {load:?}");
        }
    }
}
