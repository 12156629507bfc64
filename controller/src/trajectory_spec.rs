//! The load reference as data: [`TrajectorySpec`], shared by the scenario files (`trajectory`)
//! and the FMU's built-in trajectories (`trajectory.kind`, `.speed`, `.offset`, `.velocity`).
//!
//! To add a trajectory: a variant of [`TrajectorySpec`] and of [`TrajectoryKind`] (with its
//! entry in `ALL`), then the compiler points at [`TrajectorySpec::build`],
//! [`TrajectorySpec::from_parts`] and [`TrajectorySpec::kind`].

use crate::choice::Choice;
use crate::choice_conversions;
use crate::trajectory::{ConstantSpeed, FigureEight, Hover, Line, Trajectory, Viviani};
use serde::{Deserialize, Serialize};

/// A load reference. Positions [m] and velocities [m/s] in the paper's inertial frame (`e3`
/// down).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TrajectorySpec {
    /// Hold `position` [m].
    Hover { position: [f64; 3] },
    /// `start + velocity t` [m].
    Line { start: [f64; 3], velocity: [f64; 3] },
    /// The spherical Lissajous (26) at speed `v_d` [m/s], shifted by `offset` [m].
    Lissajous { v_d: f64, offset: [f64; 3] },
    /// The curve of Sec. VII-B4 at speed `v_d` [m/s], shifted by `offset` [m].
    FigureEight { v_d: f64, offset: [f64; 3] },
}

/// Which [`TrajectorySpec`] (the FMU's `trajectory.kind`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrajectoryKind {
    Hover,
    Line,
    Lissajous,
    FigureEight,
}

impl Choice for TrajectoryKind {
    const WHAT: &'static str = "trajectory kind";
    const ALL: &'static [Self] = &[
        TrajectoryKind::Hover,
        TrajectoryKind::Line,
        TrajectoryKind::Lissajous,
        TrajectoryKind::FigureEight,
    ];
    fn name(self) -> &'static str {
        match self {
            TrajectoryKind::Hover => "hover",
            TrajectoryKind::Line => "line",
            TrajectoryKind::Lissajous => "lissajous",
            TrajectoryKind::FigureEight => "figure-eight",
        }
    }
    fn help(self) -> &'static str {
        match self {
            TrajectoryKind::Hover => "hover at the offset",
            TrajectoryKind::Line => "the line offset + velocity t",
            TrajectoryKind::Lissajous => {
                "the spherical Lissajous (26) at the speed, plus the offset"
            }
            TrajectoryKind::FigureEight => "the Sec. VII-B4 curve at the speed, plus the offset",
        }
    }
}
choice_conversions!(TrajectoryKind);

impl TrajectorySpec {
    pub fn kind(&self) -> TrajectoryKind {
        match self {
            TrajectorySpec::Hover { .. } => TrajectoryKind::Hover,
            TrajectorySpec::Line { .. } => TrajectoryKind::Line,
            TrajectorySpec::Lissajous { .. } => TrajectoryKind::Lissajous,
            TrajectorySpec::FigureEight { .. } => TrajectoryKind::FigureEight,
        }
    }

    /// The spec of `kind` from the FMU's flat parameters: `offset` is the hover point, the
    /// line's start or the curve's shift [m]; `velocity` the line's [m/s]; `speed` the curve's
    /// `v_d` [m/s]. Parameters a kind does not use are ignored.
    pub fn from_parts(
        kind: TrajectoryKind,
        offset: [f64; 3],
        velocity: [f64; 3],
        speed: f64,
    ) -> Self {
        match kind {
            TrajectoryKind::Hover => TrajectorySpec::Hover { position: offset },
            TrajectoryKind::Line => TrajectorySpec::Line {
                start: offset,
                velocity,
            },
            TrajectoryKind::Lissajous => TrajectorySpec::Lissajous { v_d: speed, offset },
            TrajectoryKind::FigureEight => TrajectorySpec::FigureEight { v_d: speed, offset },
        }
    }

    /// The FMU's flat parameters of this spec (the inverse of [`TrajectorySpec::from_parts`]):
    /// `(kind, offset, velocity, speed)`, zero where the kind has no such value.
    pub fn parts(&self) -> (TrajectoryKind, [f64; 3], [f64; 3], f64) {
        let zero = [0.0; 3];
        match *self {
            TrajectorySpec::Hover { position } => (TrajectoryKind::Hover, position, zero, 0.0),
            TrajectorySpec::Line { start, velocity } => {
                (TrajectoryKind::Line, start, velocity, 0.0)
            }
            TrajectorySpec::Lissajous { v_d, offset } => {
                (TrajectoryKind::Lissajous, offset, zero, v_d)
            }
            TrajectorySpec::FigureEight { v_d, offset } => {
                (TrajectoryKind::FigureEight, offset, zero, v_d)
            }
        }
    }

    /// An error unless every value is finite and a speed is non-negative.
    pub fn validate(&self) -> Result<(), String> {
        let finite3 = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
        let ok = match self {
            TrajectorySpec::Hover { position } => finite3(position),
            TrajectorySpec::Line { start, velocity } => finite3(start) && finite3(velocity),
            TrajectorySpec::Lissajous { v_d, offset }
            | TrajectorySpec::FigureEight { v_d, offset } => {
                v_d.is_finite() && *v_d >= 0.0 && finite3(offset)
            }
        };
        if ok {
            Ok(())
        } else {
            Err("trajectory: values must be finite (and v_d non-negative)".into())
        }
    }

    /// The trajectory, ready to sample.
    pub fn build(&self) -> Box<dyn Trajectory> {
        match *self {
            TrajectorySpec::Hover { position } => Box::new(Hover {
                position: position.into(),
            }),
            TrajectorySpec::Line { start, velocity } => Box::new(Line {
                start: start.into(),
                velocity: velocity.into(),
            }),
            TrajectorySpec::Lissajous { v_d, offset } => {
                Box::new(ConstantSpeed::new(Viviani, v_d, offset.into()))
            }
            TrajectorySpec::FigureEight { v_d, offset } => {
                Box::new(ConstantSpeed::new(FigureEight, v_d, offset.into()))
            }
        }
    }
}
