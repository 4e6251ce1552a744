//! Shards of a sweep: the I-th of N disjoint slices, given on the command
//! line (`--shard I/N`) or taken from the batch scheduler that runs the task
//! (`--shard auto`: a Slurm array task or a Kubernetes Indexed Job's pod).

use crate::error::{Error, Result};

/// The I-th (1-based) of N disjoint slices of a sweep, for batch schedulers;
/// written and parsed as `I/N`, e.g. `2/8`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// Shard `index` (1-based) of `count`; needs 1 <= index <= count.
    pub fn new(index: usize, count: usize) -> Result<Shard> {
        if count == 0 || index == 0 || index > count {
            return Err(Error::InvalidArgument {
                name: "shard",
                value: format!("{index}/{count}"),
                expected: "I/N with 1 <= I <= N",
            });
        }
        Ok(Shard { index, count })
    }

    /// This shard's episodes of `0..episodes`: every N-th from I - 1, so
    /// that each shard gets every cup and a like share of the work.
    pub fn indices(self, episodes: usize) -> Vec<usize> {
        (0..episodes)
            .filter(|k| k % self.count == self.index - 1)
            .collect()
    }

    /// The number of shards, N.
    pub fn count(self) -> usize {
        self.count
    }
}

fn bad_shard(s: &str) -> Error {
    Error::InvalidArgument {
        name: "shard",
        value: s.to_owned(),
        expected: "I/N, two whole numbers with 1 <= I <= N, or auto",
    }
}

impl std::str::FromStr for Shard {
    type Err = Error;

    fn from_str(s: &str) -> Result<Shard> {
        let (i, n) = s.split_once('/').ok_or_else(|| bad_shard(s))?;
        let i = i.parse().map_err(|_| bad_shard(s))?;
        let n = n.parse().map_err(|_| bad_shard(s))?;
        Shard::new(i, n)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// `--shard`: a slice given as `I/N`, or `auto` (from the scheduler).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardArg {
    Fixed(Shard),
    Auto,
}

impl std::str::FromStr for ShardArg {
    type Err = Error;

    fn from_str(s: &str) -> Result<ShardArg> {
        if s == "auto" {
            Ok(ShardArg::Auto)
        } else {
            s.parse().map(ShardArg::Fixed)
        }
    }
}

/// The variables of a Slurm array task (`sbatch --array`).
pub const SLURM_TASK_ID: &str = "SLURM_ARRAY_TASK_ID";
pub const SLURM_TASK_MIN: &str = "SLURM_ARRAY_TASK_MIN";
pub const SLURM_TASK_MAX: &str = "SLURM_ARRAY_TASK_MAX";
pub const SLURM_TASK_COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
pub const SLURM_TASK_STEP: &str = "SLURM_ARRAY_TASK_STEP";
/// A Kubernetes Indexed Job's pod index, 0-based (set by Kubernetes).
pub const K8S_INDEX: &str = "JOB_COMPLETION_INDEX";
/// The Indexed Job's `completions`, which Kubernetes does not pass to the
/// pod: the manifest sets it or the command gives `--shards N` (or both,
/// agreeing).
pub const SHARDS_VAR: &str = "BEERPONG_SHARDS";

/// Where `--shard auto` found its slice, for the task's log.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ShardSource {
    /// Slurm array task `id` of the array `min..=max` (every `step`-th).
    Slurm { id: u64, min: u64, step: u64 },
    /// Kubernetes Indexed Job pod `index` (0-based).
    Kubernetes { index: u64 },
}

impl std::fmt::Display for ShardSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ShardSource::Slurm { id, min, step } => {
                write!(f, "Slurm array task {id} of the array from {min}, step {step}")
            }
            ShardSource::Kubernetes { index } => write!(f, "Kubernetes Indexed Job index {index}"),
        }
    }
}

/// The shard of this task, from the scheduler's variables as `env` gives
/// them (the process environment in use, a map in tests): a Slurm array
/// task first, else a Kubernetes Indexed Job, whose count is `shards` or
/// else `BEERPONG_SHARDS`. `shards` must agree with a Slurm array's size.
pub fn from_env(env: impl Fn(&str) -> Option<String>, shards: Option<usize>) -> Result<(Shard, ShardSource)> {
    let var = |name: &'static str| Var {
        name,
        value: env(name),
    };
    let (shard, source) = if let Some(id) = var(SLURM_TASK_ID).number()? {
        slurm(id, &var)?
    } else if let Some(index) = var(K8S_INDEX).number()? {
        kubernetes(index, shards, &var)?
    } else {
        return Err(Error::NoShardEnv {
            looked_for: vec![SLURM_TASK_ID, K8S_INDEX],
        });
    };
    match shards {
        Some(n) if n != shard.count => Err(Error::ShardCount {
            given: n,
            scheduler: shard.count,
        }),
        _ => Ok((shard, source)),
    }
}

/// One scheduler variable, read once.
struct Var {
    name: &'static str,
    value: Option<String>,
}

impl Var {
    /// The variable as a whole number, `None` if unset.
    fn number(&self) -> Result<Option<u64>> {
        self.value
            .as_deref()
            .map(|v| {
                v.trim()
                    .parse()
                    .map_err(|_| self.bad("a whole number >= 0".into()))
            })
            .transpose()
    }

    fn bad(&self, expected: String) -> Error {
        Error::ShardEnv {
            variable: self.name,
            value: self.value.clone(),
            expected,
        }
    }
}

/// A Slurm array task: its place in the array, which may start anywhere
/// (`--array=0-3`, `1-4`, `5-7`) and step (`1-7:2`); a list with gaps
/// (`1,3,8`) has no place for each id and is refused.
fn slurm(id: u64, var: &impl Fn(&'static str) -> Var) -> Result<(Shard, ShardSource)> {
    let min_var = var(SLURM_TASK_MIN);
    let min = min_var
        .number()?
        .ok_or_else(|| min_var.bad(format!("the array's first task id (with {SLURM_TASK_ID})")))?;
    let step_var = var(SLURM_TASK_STEP);
    let step = step_var.number()?.unwrap_or(1);
    if step == 0 {
        return Err(step_var.bad("a step of 1 or more".into()));
    }
    let (max_var, count_var) = (var(SLURM_TASK_MAX), var(SLURM_TASK_COUNT));
    let span = max_var
        .number()?
        .map(|max| {
            (max >= min)
                .then(|| (max - min) / step + 1)
                .ok_or_else(|| max_var.bad(format!("a last task id >= {SLURM_TASK_MIN} = {min}")))
        })
        .transpose()?;
    let count = match (count_var.number()?, span) {
        (Some(c), Some(s)) if c != s => {
            return Err(count_var.bad(format!(
                "{s} tasks, as {SLURM_TASK_MIN}..{SLURM_TASK_MAX} (step {step}) has: an array with gaps has no shard for each task"
            )));
        }
        (Some(c), _) => c,
        (None, Some(s)) => s,
        (None, None) => {
            return Err(count_var.bad(format!("the array's size (or {SLURM_TASK_MAX})")));
        }
    };
    if count == 0 {
        return Err(count_var.bad("1 or more tasks".into()));
    }
    let place = id.checked_sub(min).filter(|d| d % step == 0).map(|d| d / step);
    let index = place.filter(|&k| k < count).ok_or_else(|| {
        var(SLURM_TASK_ID).bad(format!("one of the array's {count} ids from {min}, step {step}"))
    })?;
    let shard = Shard::new(index as usize + 1, count as usize)?;
    Ok((shard, ShardSource::Slurm { id, min, step }))
}

/// A Kubernetes Indexed Job's pod: index 0..completions.
fn kubernetes(
    index: u64,
    shards: Option<usize>,
    var: &impl Fn(&'static str) -> Var,
) -> Result<(Shard, ShardSource)> {
    let count_var = var(SHARDS_VAR);
    let count = match (shards, count_var.number()?) {
        (Some(n), Some(v)) if n as u64 != v => {
            return Err(Error::ShardCount {
                given: n,
                scheduler: v as usize,
            });
        }
        (Some(n), _) => n as u64,
        (None, Some(v)) => v,
        (None, None) => {
            return Err(count_var.bad(format!(
                "the Indexed Job's completions (or --shards N), with {K8S_INDEX}"
            )));
        }
    };
    if count == 0 {
        return Err(count_var.bad("1 or more shards".into()));
    }
    if index >= count {
        return Err(var(K8S_INDEX).bad(format!("an index 0..{} of {count} shards", count - 1)));
    }
    let shard = Shard::new(index as usize + 1, count as usize)?;
    Ok((shard, ShardSource::Kubernetes { index }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn env(vars: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let map: HashMap<String, String> = vars.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        move |k| map.get(k).cloned()
    }

    fn shard(vars: &[(&str, &str)], shards: Option<usize>) -> Result<Shard> {
        from_env(env(vars), shards).map(|(s, _)| s)
    }

    #[test]
    fn shards_parse_as_i_of_n_or_auto_and_reject_the_rest() {
        let s: Shard = "2/3".parse().unwrap();
        assert_eq!(s, Shard::new(2, 3).unwrap());
        assert_eq!(s.to_string(), "2/3");
        assert_eq!(s.indices(8), vec![1, 4, 7]);
        assert_eq!("auto".parse::<ShardArg>().unwrap(), ShardArg::Auto);
        assert_eq!("2/3".parse::<ShardArg>().unwrap(), ShardArg::Fixed(s));
        for bad in [
            "3", "x/3", "1/y", "0/3", "4/3", "1/0", "-1/3", "1/2/3", "Auto", "",
        ] {
            match bad.parse::<ShardArg>().unwrap_err() {
                Error::InvalidArgument { name: "shard", .. } => {}
                other => panic!("{bad}: {other:?}"),
            }
        }
        let err = "4/3".parse::<Shard>().unwrap_err().to_string();
        assert!(err.contains("4/3") && err.contains("1 <= I <= N"), "{err}");
    }

    #[test]
    fn a_slurm_array_gives_the_shard_whatever_its_numbering() {
        let task = |id: &str, min: &str, max: &str| {
            shard(
                &[(SLURM_TASK_ID, id), (SLURM_TASK_MIN, min), (SLURM_TASK_MAX, max)],
                None,
            )
            .unwrap()
        };
        // 1-based (`--array=1-3`), 0-based (`0-2`), from anywhere (`5-7`).
        assert_eq!(task("1", "1", "3"), Shard::new(1, 3).unwrap());
        assert_eq!(task("3", "1", "3"), Shard::new(3, 3).unwrap());
        assert_eq!(task("0", "0", "2"), Shard::new(1, 3).unwrap());
        assert_eq!(task("2", "0", "2"), Shard::new(3, 3).unwrap());
        assert_eq!(task("6", "5", "7"), Shard::new(2, 3).unwrap());
        // The count alone, or with the max when they agree; a step (`1-7:2`).
        let by_count = [
            (SLURM_TASK_ID, "4"),
            (SLURM_TASK_MIN, "3"),
            (SLURM_TASK_COUNT, "2"),
        ];
        assert_eq!(shard(&by_count, None).unwrap(), Shard::new(2, 2).unwrap());
        let stepped = [
            (SLURM_TASK_ID, "5"),
            (SLURM_TASK_MIN, "1"),
            (SLURM_TASK_MAX, "7"),
            (SLURM_TASK_COUNT, "4"),
            (SLURM_TASK_STEP, "2"),
        ];
        assert_eq!(shard(&stepped, None).unwrap(), Shard::new(3, 4).unwrap());
        let (_, source) = from_env(env(&stepped), Some(4)).unwrap();
        assert_eq!(
            source,
            ShardSource::Slurm {
                id: 5,
                min: 1,
                step: 2
            }
        );
        assert!(source.to_string().contains("Slurm array task 5"));
        // Slurm wins over a Kubernetes index (a pod inside a Slurm job?).
        let both = [
            (SLURM_TASK_ID, "2"),
            (SLURM_TASK_MIN, "1"),
            (SLURM_TASK_COUNT, "2"),
            (K8S_INDEX, "0"),
        ];
        assert_eq!(shard(&both, None).unwrap(), Shard::new(2, 2).unwrap());
    }

    #[test]
    fn a_kubernetes_index_gives_the_shard_with_the_count_from_flag_or_variable() {
        let (s, source) = from_env(env(&[(K8S_INDEX, "0")]), Some(4)).unwrap();
        assert_eq!(
            (s, source),
            (Shard::new(1, 4).unwrap(), ShardSource::Kubernetes { index: 0 })
        );
        let vars = [(K8S_INDEX, "3"), (SHARDS_VAR, "4")];
        assert_eq!(shard(&vars, None).unwrap(), Shard::new(4, 4).unwrap());
        // The flag and the variable must agree.
        match shard(&vars, Some(5)).unwrap_err() {
            Error::ShardCount {
                given: 5,
                scheduler: 4,
            } => {}
            other => panic!("{other:?}"),
        }
    }

    /// The variable an error names, and its value.
    fn blamed(vars: &[(&str, &str)], shards: Option<usize>) -> (&'static str, Option<String>) {
        match shard(vars, shards).unwrap_err() {
            Error::ShardEnv { variable, value, .. } => (variable, value),
            other => panic!("{vars:?}: {other:?}"),
        }
    }

    #[test]
    fn nonsense_in_the_environment_is_an_error_naming_the_variable() {
        let some = |v: &str| Some(v.to_owned());
        let err = shard(&[("SLURM_JOB_ID", "7")], None).unwrap_err();
        match &err {
            Error::NoShardEnv { looked_for } => assert_eq!(looked_for, &[SLURM_TASK_ID, K8S_INDEX]),
            other => panic!("{other:?}"),
        }
        let text = err.to_string();
        assert!(text.contains(SLURM_TASK_ID) && text.contains(K8S_INDEX), "{text}");
        let id = |v| (SLURM_TASK_ID, v);
        let min = |v| (SLURM_TASK_MIN, v);
        let max = |v| (SLURM_TASK_MAX, v);
        let count = |v| (SLURM_TASK_COUNT, v);
        for (vars, variable, value) in [
            (vec![id("x"), min("1"), max("3")], SLURM_TASK_ID, some("x")),
            (vec![id("-1"), min("0"), max("3")], SLURM_TASK_ID, some("-1")),
            (vec![id("2")], SLURM_TASK_MIN, None),
            (vec![id("2"), min("1")], SLURM_TASK_COUNT, None),
            (vec![id("2"), min("1"), max("0")], SLURM_TASK_MAX, some("0")),
            (vec![id("4"), min("1"), max("3")], SLURM_TASK_ID, some("4")),
            (vec![id("0"), min("1"), max("3")], SLURM_TASK_ID, some("0")),
            (vec![id("2"), min("1"), count("0")], SLURM_TASK_COUNT, some("0")),
            // `--array=1,3,8`: three tasks spread over 1..8.
            (
                vec![id("3"), min("1"), max("8"), count("3")],
                SLURM_TASK_COUNT,
                some("3"),
            ),
            (
                vec![id("2"), min("1"), max("7"), (SLURM_TASK_STEP, "2")],
                SLURM_TASK_ID,
                some("2"),
            ),
            (
                vec![id("1"), min("1"), max("7"), (SLURM_TASK_STEP, "0")],
                SLURM_TASK_STEP,
                some("0"),
            ),
            (vec![(K8S_INDEX, "1")], SHARDS_VAR, None),
            (
                vec![(K8S_INDEX, "1"), (SHARDS_VAR, "two")],
                SHARDS_VAR,
                some("two"),
            ),
            (vec![(K8S_INDEX, "0"), (SHARDS_VAR, "0")], SHARDS_VAR, some("0")),
            (vec![(K8S_INDEX, "4"), (SHARDS_VAR, "4")], K8S_INDEX, some("4")),
            (
                vec![(K8S_INDEX, "1.5"), (SHARDS_VAR, "4")],
                K8S_INDEX,
                some("1.5"),
            ),
        ] {
            assert_eq!(blamed(&vars, None), (variable, value), "{vars:?}");
        }
        let err = shard(&[id("4"), min("1"), max("3")], None)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("SLURM_ARRAY_TASK_ID = 4") && err.contains("3 ids from 1"),
            "{err}"
        );
        match shard(&[id("1"), min("1"), max("3")], Some(2)).unwrap_err() {
            Error::ShardCount {
                given: 2,
                scheduler: 3,
            } => {}
            other => panic!("{other:?}"),
        }
    }
}
