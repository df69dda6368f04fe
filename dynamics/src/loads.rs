//! Load steps (the ANSYS `LSWRITE`/`LSSOLVE` structure) → time grid and load values.
//!
//! A history has `nchannels` load channels (a channel is whatever the caller maps it to:
//! a nodal force component, a pitch moment, a road height). Load step `i` covers
//! `(t_{i−1}, t_i]` (`t_0 = 0`) with time step Δt_i and sets some channels to new values;
//! channels it does not mention keep their value. With `Stepped` application a new value
//! holds on the whole step; with `Ramped` it goes linearly from the previous value at
//! `t_{i−1}` to the new one at `t_i`. Before the first step (t = 0) every channel is 0.
//! The grid of step i has `n_i = ⌈(t_i − t_{i−1})/Δt_i⌉` equal steps (Δt shortened to
//! land exactly on `t_i`).

use super::DynError;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Application {
    Stepped,
    Ramped,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LoadStep {
    pub end_time: f64,
    pub time_step: f64,
    pub application: Application,
    /// `(channel, value)` pairs set by this step.
    pub values: Vec<(usize, f64)>,
}

/// A validated load history.
#[derive(Clone, Debug)]
pub struct LoadHistory {
    nchannels: usize,
    steps: Vec<LoadStep>,
    /// Channel values at the end of each step (index 0 = before the first step).
    ends: Vec<Vec<f64>>,
}

/// One point of the time grid: time and the load step it belongs to (`None` at t = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridPoint {
    pub time: f64,
    pub step: Option<usize>,
}

impl LoadHistory {
    /// Validate: at least one step, end times strictly increasing and > 0, Δt > 0,
    /// channels in range, values finite.
    pub fn new(nchannels: usize, steps: Vec<LoadStep>) -> Result<Self, DynError> {
        if steps.is_empty() {
            return Err(DynError::BadLoadStep {
                step: 0,
                reason: "at least one load step is needed".into(),
            });
        }
        let mut prev = 0.0;
        let mut ends = vec![vec![0.0; nchannels]];
        for (i, s) in steps.iter().enumerate() {
            let bad = |reason: String| DynError::BadLoadStep {
                step: i + 1,
                reason,
            };
            if !(s.end_time.is_finite() && s.end_time > prev) {
                return Err(bad(format!(
                    "end time {} s must be greater than the previous end time {prev} s",
                    s.end_time
                )));
            }
            if !(s.time_step.is_finite() && s.time_step > 0.0) {
                return Err(bad(format!("time step {} s must be > 0", s.time_step)));
            }
            if s.time_step > s.end_time - prev + 1e-12 * s.end_time {
                return Err(bad(format!(
                    "time step {} s is longer than the load step ({} s)",
                    s.time_step,
                    s.end_time - prev
                )));
            }
            let mut end = ends[i].clone();
            for &(c, v) in &s.values {
                if c >= nchannels {
                    return Err(bad(format!("load channel {c} does not exist")));
                }
                if !v.is_finite() {
                    return Err(bad(format!("load value {v} is not finite")));
                }
                end[c] = v;
            }
            ends.push(end);
            prev = s.end_time;
        }
        Ok(Self {
            nchannels,
            steps,
            ends,
        })
    }

    pub fn nchannels(&self) -> usize {
        self.nchannels
    }
    pub fn steps(&self) -> &[LoadStep] {
        &self.steps
    }
    pub fn end_time(&self) -> f64 {
        self.steps.last().map_or(0.0, |s| s.end_time)
    }

    /// The time grid, starting at t = 0.
    pub fn grid(&self) -> Vec<GridPoint> {
        let mut g = vec![GridPoint {
            time: 0.0,
            step: None,
        }];
        let mut t0 = 0.0;
        for (i, s) in self.steps.iter().enumerate() {
            let span = s.end_time - t0;
            let n = ((span / s.time_step) - 1e-9).ceil().max(1.0) as usize;
            for k in 1..=n {
                let t = if k == n {
                    s.end_time
                } else {
                    t0 + span * k as f64 / n as f64
                };
                g.push(GridPoint {
                    time: t,
                    step: Some(i),
                });
            }
            t0 = s.end_time;
        }
        g
    }

    /// Channel values at a grid point.
    pub fn values_at(&self, p: GridPoint, out: &mut [f64]) {
        match p.step {
            None => out.copy_from_slice(&self.ends[0]),
            Some(i) => {
                let s = &self.steps[i];
                let (prev, end) = (&self.ends[i], &self.ends[i + 1]);
                match s.application {
                    Application::Stepped => out.copy_from_slice(end),
                    Application::Ramped => {
                        let t0 = if i == 0 {
                            0.0
                        } else {
                            self.steps[i - 1].end_time
                        };
                        let w = ((p.time - t0) / (s.end_time - t0)).clamp(0.0, 1.0);
                        for c in 0..self.nchannels {
                            out[c] = prev[c] + w * (end[c] - prev[c]);
                        }
                    }
                }
            }
        }
    }

    /// Channel values at any time t ≥ 0 (the step containing t, `(t_{i−1}, t_i]`; beyond
    /// the last end time the final values).
    pub fn values(&self, t: f64, out: &mut [f64]) {
        let step = if t <= 0.0 {
            None
        } else {
            Some(
                self.steps
                    .iter()
                    .position(|s| t <= s.end_time)
                    .unwrap_or(self.steps.len() - 1),
            )
        };
        self.values_at(GridPoint { time: t, step }, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_structure_stepped_and_ramped() {
        let steps = vec![
            LoadStep {
                end_time: 3.0,
                time_step: 0.01,
                application: Application::Stepped,
                values: vec![],
            },
            LoadStep {
                end_time: 7.0,
                time_step: 0.01,
                application: Application::Stepped,
                values: vec![(0, 386.2)],
            },
            LoadStep {
                end_time: 10.0,
                time_step: 0.01,
                application: Application::Ramped,
                values: vec![(1, 30.0)],
            },
        ];
        let h = LoadHistory::new(2, steps).unwrap();
        let g = h.grid();
        assert_eq!(g.len(), 1001);
        assert_eq!(g[300].time, 3.0);
        let mut v = [0.0; 2];
        h.values_at(g[300], &mut v);
        assert_eq!(v, [0.0, 0.0]);
        h.values_at(g[301], &mut v);
        assert_eq!(v, [386.2, 0.0]);
        h.values(8.5, &mut v);
        assert!((v[1] - 15.0).abs() < 1e-12 && v[0] == 386.2);
        let bad = vec![
            LoadStep {
                end_time: 3.0,
                time_step: 0.01,
                application: Application::Stepped,
                values: vec![],
            },
            LoadStep {
                end_time: 3.0,
                time_step: 0.01,
                application: Application::Stepped,
                values: vec![],
            },
        ];
        assert!(matches!(
            LoadHistory::new(1, bad),
            Err(DynError::BadLoadStep { step: 2, .. })
        ));
    }
}
