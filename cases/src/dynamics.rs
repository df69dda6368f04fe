//! Runners for `frame2d` and `bounce_pitch` cases.
