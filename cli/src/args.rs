//! clap's arguments of a settings table ([`gearpair_study::registry`]): one
//! argument per row, its flag, value name, parser, default and help from
//! the row, and the table's settings read back from the matches.

use clap::error::ErrorKind;
use clap::{value_parser, Arg, ArgAction, ArgMatches, Args, Command, FromArgMatches};
use gearpair_study::registry::{Kind, Row, Table, Value};
use gearpair_study::sweep::{Direction, Spacing};
use gearpair_study::Case;
use std::str::FromStr;

/// The settings of table `T` as command-line arguments (`#[command(flatten)]`).
#[derive(Clone, Debug, PartialEq)]
pub struct TableArgs<T>(pub T);

/// A flag's value name as clap's derive writes it: `--t-in` takes `<T_IN>`.
fn value_name(long: &str) -> String {
    long.to_ascii_uppercase().replace('-', "_")
}

/// A parser of `T` by its `FromStr` (its message after clap's "invalid value").
fn parsed<T>() -> impl Fn(&str) -> Result<T, T::Err> + Clone + Send + Sync + 'static
where
    T: FromStr,
{
    |s: &str| T::from_str(s)
}

/// The argument of `row`.
pub fn arg(row: &Row) -> Arg {
    let long = row.name.flag.trim_start_matches("--");
    let a = Arg::new(row.name.keyword).long(long).help(row.doc.trim());
    if row.kind == Kind::Switch {
        // On by default; the flag `--no-NAME` turns it off.
        return a.action(ArgAction::SetFalse);
    }
    let a = a.value_name(value_name(long)).action(if row.kind.list() { ArgAction::Append } else { ArgAction::Set });
    let a = match row.kind {
        Kind::Count => a.value_parser(value_parser!(usize)),
        Kind::Real | Kind::OptionalReal => a.value_parser(value_parser!(f64)),
        Kind::Seed | Kind::OptionalSeed => a.value_parser(value_parser!(u32)),
        Kind::Cases => a.value_parser(parsed::<Case>()).value_delimiter(','),
        Kind::Reals => a.value_parser(value_parser!(f64)).value_delimiter(','),
        Kind::Spacing => a.value_parser(parsed::<Spacing>()),
        Kind::Direction => a.value_parser(parsed::<Direction>()),
        Kind::Switch => a,
    };
    match (row.default)().items() {
        Some(items) => a.default_values(items),
        None => a,
    }
}

fn one<T: Clone + Send + Sync + 'static>(m: &ArgMatches, id: &str) -> Option<T> {
    m.get_one::<T>(id).cloned()
}

fn many<T: Clone + Send + Sync + 'static>(m: &ArgMatches, id: &str) -> Option<Vec<T>> {
    m.get_many::<T>(id).map(|v| v.cloned().collect())
}

/// The value of `row` in `m` (its default when not there).
pub fn read(m: &ArgMatches, row: &Row) -> Value {
    let id = row.name.keyword;
    let given = match row.kind {
        Kind::Count => one(m, id).map(Value::Count),
        Kind::Real => one(m, id).map(Value::Real),
        Kind::OptionalReal => Some(Value::OptionalReal(one(m, id))),
        Kind::Seed => one(m, id).map(Value::Seed),
        Kind::OptionalSeed => Some(Value::OptionalSeed(one(m, id))),
        Kind::Switch => one(m, id).map(Value::Switch),
        Kind::Cases => many(m, id).map(Value::Cases),
        Kind::Reals => many(m, id).map(Value::Reals),
        Kind::Spacing => one(m, id).map(Value::Spacing),
        Kind::Direction => one(m, id).map(Value::Direction),
    };
    given.unwrap_or_else(row.default)
}

impl<T: Table> FromArgMatches for TableArgs<T> {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let mut settings = T::default();
        for &k in T::KEYS {
            settings.set(k, read(m, T::row(k))).map_err(|e| clap::Error::raw(ErrorKind::InvalidValue, e))?;
        }
        Ok(TableArgs(settings))
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl<T: Table> Args for TableArgs<T> {
    fn augment_args(cmd: Command) -> Command {
        T::rows().iter().fold(cmd, |c, r| c.arg(arg(r)))
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gearpair_study::sweep::SweepSettings;
    use gearpair_study::StudySettings;

    fn parse<T: Table>(args: &[&str]) -> Result<T, clap::Error> {
        let cmd = TableArgs::<T>::augment_args(Command::new("gearpair").no_binary_name(true));
        TableArgs::<T>::from_arg_matches(&cmd.try_get_matches_from(args)?).map(|a| a.0)
    }

    #[test]
    fn no_flag_gives_the_tables_defaults() {
        assert_eq!(parse::<StudySettings>(&[]).unwrap(), StudySettings::default());
        assert_eq!(parse::<SweepSettings>(&[]).unwrap(), SweepSettings::default());
    }

    #[test]
    fn each_kind_of_flag_sets_its_setting() {
        let s =
            parse::<StudySettings>(&["--cases", "B,C", "--discard", "0.1", "--no-ablation", "--te-sigma-scan", "3", "--tol=-1"]).unwrap();
        let want = StudySettings {
            cases: vec![Case::B, Case::C],
            discard: Some(0.1),
            ablation: false,
            te_sigma_scan: vec![3.0],
            tol: -1.0,
            ..StudySettings::default()
        };
        assert_eq!(s, want);
        let w = parse::<SweepSettings>(&["--from", "1000", "--spacing", "log", "--direction", "up", "--seed", "7"]).unwrap();
        let want =
            SweepSettings { from_rpm: 1000.0, spacing: Spacing::Log, direction: Direction::Up, seed: Some(7), ..SweepSettings::default() };
        assert_eq!(w, want);
        let e = parse::<SweepSettings>(&["--direction", "sideways"]).unwrap_err().to_string();
        assert!(e.contains("'--direction <DIRECTION>': unknown direction 'sideways' (allowed: up, down, both, independent)"), "{e}");
    }
}
