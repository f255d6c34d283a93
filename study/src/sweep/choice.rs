//! The sweep's choices by name: the direction the speeds are visited in,
//! its legs, and the spacing of the speeds (values of the settings table,
//! [`crate::registry::Value`]).

use std::fmt;
use std::str::FromStr;

/// Which way the speeds are visited.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    Up,
    Down,
    Both,
    Independent,
}

/// One curve of a sweep: a directed leg or the independent speeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Leg {
    Up,
    Down,
    Independent,
}

impl Direction {
    pub const NAMES: [&'static str; 4] = ["up", "down", "both", "independent"];

    /// The curves this direction runs.
    pub fn legs(self) -> Vec<Leg> {
        match self {
            Direction::Up => vec![Leg::Up],
            Direction::Down => vec![Leg::Down],
            Direction::Both => vec![Leg::Up, Leg::Down],
            Direction::Independent => vec![Leg::Independent],
        }
    }
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(Direction::NAMES[*self as usize])
    }
}

/// A name of a direction or a spacing that is not one.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} '{given}' (allowed: {})", .allowed.join(", "))]
pub struct UnknownChoice {
    pub what: &'static str,
    pub given: String,
    pub allowed: &'static [&'static str],
}

impl FromStr for Direction {
    type Err = UnknownChoice;
    fn from_str(s: &str) -> Result<Direction, UnknownChoice> {
        match s.trim().to_ascii_lowercase().as_str() {
            "up" => Ok(Direction::Up),
            "down" => Ok(Direction::Down),
            "both" => Ok(Direction::Both),
            "independent" => Ok(Direction::Independent),
            _ => Err(UnknownChoice { what: "direction", given: s.to_string(), allowed: &Direction::NAMES }),
        }
    }
}

impl Leg {
    pub fn name(self) -> &'static str {
        match self {
            Leg::Up => "up",
            Leg::Down => "down",
            Leg::Independent => "independent",
        }
    }
}

/// How the speeds are spaced between --from and --to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    Lin,
    Log,
}

impl Spacing {
    pub const NAMES: [&'static str; 2] = ["lin", "log"];
}

impl fmt::Display for Spacing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(Spacing::NAMES[*self as usize])
    }
}

impl FromStr for Spacing {
    type Err = UnknownChoice;
    fn from_str(s: &str) -> Result<Spacing, UnknownChoice> {
        match s.trim().to_ascii_lowercase().as_str() {
            "lin" | "linear" => Ok(Spacing::Lin),
            "log" => Ok(Spacing::Log),
            _ => Err(UnknownChoice { what: "spacing", given: s.to_string(), allowed: &Spacing::NAMES }),
        }
    }
}
