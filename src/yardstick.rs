//! The physical yardstick of `brakefe bench`: the machine's memory read bandwidth and,
//! per case, the time a step would take if it only had to stream its bytes once.
//!
//! ```text
//!     bound = bytes read per step / read bandwidth,   ratio = measured step time / bound
//! ```
//!
//! The bandwidth is that of one thread (the factorisation and the solves run
//! sequentially), measured by summing a 256 MiB array of f64 — far larger than any cache —
//! with eight independent accumulators (so the additions do not wait on each other and
//! memory is the limit), the median and the best of `runs` passes. A few lines of timing code: no crate
//! measures exactly this (single-thread streaming read) without pulling in a benchmark
//! harness.

use std::time::Instant;

/// Array length of the bandwidth measurement: 32 Mi f64 = 256 MiB.
const STREAM_LEN: usize = 32 << 20;

/// Σ x, with eight accumulators over chunks of eight.
fn streaming_sum(x: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let chunks = x.chunks_exact(8);
    let rest: f64 = chunks.remainder().iter().sum();
    for c in chunks {
        for k in 0..8 {
            acc[k] += c[k];
        }
    }
    acc.iter().sum::<f64>() + rest
}

/// Single-thread read bandwidth over `runs` passes, bytes per second: (median, best).
/// On a machine shared with other work a pass can be descheduled part-way, which only
/// lowers its rate, so the best pass is the closer estimate of what the memory delivers.
pub fn read_bandwidth(runs: usize) -> (f64, f64) {
    let x: Vec<f64> = (0..STREAM_LEN).map(|i| (i % 7) as f64).collect();
    let mut rates: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let clock = Instant::now();
            std::hint::black_box(streaming_sum(std::hint::black_box(&x)));
            (8 * STREAM_LEN) as f64 / clock.elapsed().as_secs_f64()
        })
        .collect();
    rates.sort_by(f64::total_cmp);
    (rates[rates.len() / 2], rates[rates.len() - 1])
}

/// The peak resident set size of this process so far (`VmHWM`), bytes; `None` where
/// `/proc/self/status` is not available.
pub fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// One row of the yardstick table.
pub struct Row {
    pub case: String,
    pub dofs: u64,
    pub method: String,
    pub peak_rss: Option<u64>,
    /// Median time of one step, s.
    pub step_seconds: f64,
    /// Bytes read per step (Cholesky), from summary.json `linear_choice`.
    pub bytes_per_step: Option<u64>,
}

/// The table: dofs, peak RSS, step time, bytes per step, the bandwidth bound (at the
/// best measured bandwidth) and the ratio of the measured step to it.
pub fn table(rows: &[Row], (median, bandwidth): (f64, f64)) -> String {
    let mut out = format!(
        "read bandwidth (one thread): median {:.2} GB/s, best {:.2} GB/s (the bound uses the best)\n\
         | case | dofs | method | peak RSS | time/step | bytes/step | bound | measured/bound |\n\
         |---|---|---|---|---|---|---|---|\n",
        median / 1e9,
        bandwidth / 1e9
    );
    for r in rows {
        let rss = r
            .peak_rss
            .map_or("–".into(), |b| format!("{:.2} GB", b as f64 / 1e9));
        let (bytes, bound, ratio) = match r.bytes_per_step {
            Some(b) => {
                let bound = b as f64 / bandwidth;
                (
                    format!("{:.1} MB", b as f64 / 1e6),
                    format!("{:.1} ms", bound * 1e3),
                    format!("{:.2}", r.step_seconds / bound),
                )
            }
            None => ("–".into(), "–".into(), "–".into()),
        };
        out.push_str(&format!(
            "| {} | {} | {} | {rss} | {:.1} ms | {bytes} | {bound} | {ratio} |\n",
            r.case,
            r.dofs,
            r.method,
            r.step_seconds * 1e3
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streaming_sum_is_the_sum() {
        let x: Vec<f64> = (0..1003).map(|i| i as f64).collect();
        assert_eq!(streaming_sum(&x), 1002.0 * 1003.0 / 2.0);
    }

    #[test]
    fn bound_and_ratio() {
        let rows = [Row {
            case: "c".into(),
            dofs: 10,
            method: "cholesky".into(),
            peak_rss: Some(2_000_000_000),
            step_seconds: 0.02,
            bytes_per_step: Some(100_000_000),
        }];
        // 100 MB at 10 GB/s: 10 ms bound, 20 ms measured → 2.00
        let t = table(&rows, (5e9, 1e10));
        assert!(t.contains("| 10.0 ms | 2.00 |"), "{t}");
        assert!(t.contains("2.00 GB"), "{t}");
    }
}
