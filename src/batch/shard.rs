//! Shards of a catalog: a stable subset of the inputs by a hash of their stems.

use std::path::Path;

use serde::{Deserialize, Serialize};
use thiserror::Error as ThisError;

use crate::batch::hash::stem_bytes;
use crate::hash::stable_hash;

/// One shard `index` of `count` (0-based): the inputs whose stem hashes to `index` modulo
/// `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, `0 ≤ index < count`.
    pub index: usize,
    /// The number of shards, `≥ 1`.
    pub count: usize,
}

/// Errors of a `--shard` value or of the Slurm variables.
#[derive(Debug, Clone, PartialEq, Eq, ThisError)]
#[error("{source_name}: {message}")]
pub struct ShardError {
    /// Where the value came from: `--shard`, or the environment variables.
    pub source_name: String,
    /// What is wrong.
    pub message: String,
}

impl Shard {
    /// The whole catalog.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` (`0 ≤ I < N`).
    ///
    /// # Errors
    ///
    /// A [`ShardError`] naming `--shard` when the text is not two integers `I/N` with
    /// `0 ≤ I < N`.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::batch::Shard;
    /// assert_eq!(Shard::parse("2/4").unwrap(), Shard { index: 2, count: 4 });
    /// assert!(Shard::parse("4/4").is_err());
    /// assert!(Shard::parse("1").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Shard, ShardError> {
        let err = |message: String| ShardError {
            source_name: "--shard".into(),
            message,
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| err(format!("{text:?} is not I/N (e.g. 0/4)")))?;
        let parse = |s: &str, what: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| err(format!("{what} {s:?} is not a whole number")))
        };
        Shard::new(parse(i, "I")?, parse(n, "N")?).map_err(|m| err(m.message))
    }

    /// The shard `index` of `count`.
    ///
    /// # Errors
    ///
    /// A [`ShardError`] unless `0 ≤ index < count`.
    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if count == 0 || index >= count {
            return Err(ShardError {
                source_name: "shard".into(),
                message: format!("{index}/{count}: need 0 <= I < N"),
            });
        }
        Ok(Shard { index, count })
    }

    /// The shard of a Slurm array task, from the variables Slurm sets in an array job, as
    /// given by `var` (`std::env::var` in the command line); `None` outside an array job
    /// (none of them set). Task `SLURM_ARRAY_TASK_ID` is shard `(ID − MIN) / STEP` of
    /// `SLURM_ARRAY_TASK_COUNT`, with `MIN` and `STEP` from `SLURM_ARRAY_TASK_MIN` (0 when
    /// unset) and `SLURM_ARRAY_TASK_STEP` (1 when unset); without the count, of
    /// `(MAX − MIN) / STEP + 1` from `SLURM_ARRAY_TASK_MAX`. So an array `--array=0-63`,
    /// `--array=1-64` or `--array=0-252:4` is 64 shards; a list with gaps (`--array=1,2,7`)
    /// is refused, since its ids are not every step from the minimum.
    ///
    /// # Errors
    ///
    /// A [`ShardError`] naming the variables and their values when the id is missing, a
    /// value is not a whole number, the step is 0, neither the count nor the maximum is
    /// set, or they disagree: the id not a step multiple from the minimum, outside
    /// `[MIN, MAX]`, the maximum not a step multiple from the minimum, a count other than
    /// `(MAX − MIN) / STEP + 1`, or an index not below the count.
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::batch::Shard;
    /// // sbatch --array=0-12:4: tasks 0, 4, 8 and 12.
    /// let env = |k: &str| match k {
    ///     "SLURM_ARRAY_TASK_ID" => Some("8".to_string()),
    ///     "SLURM_ARRAY_TASK_MIN" => Some("0".to_string()),
    ///     "SLURM_ARRAY_TASK_MAX" => Some("12".to_string()),
    ///     "SLURM_ARRAY_TASK_STEP" => Some("4".to_string()),
    ///     "SLURM_ARRAY_TASK_COUNT" => Some("4".to_string()),
    ///     _ => None,
    /// };
    /// assert_eq!(Shard::from_slurm(env).unwrap(), Some(Shard { index: 2, count: 4 }));
    /// assert_eq!(Shard::from_slurm(|_| None).unwrap(), None);
    /// ```
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, ShardError> {
        const ID: &str = "SLURM_ARRAY_TASK_ID";
        const COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
        const MIN: &str = "SLURM_ARRAY_TASK_MIN";
        const MAX: &str = "SLURM_ARRAY_TASK_MAX";
        const STEP: &str = "SLURM_ARRAY_TASK_STEP";
        let err = |message: String| ShardError {
            source_name: "the Slurm array variables".into(),
            message,
        };
        let mut values = [None; 5];
        for (slot, name) in values.iter_mut().zip([ID, COUNT, MIN, MAX, STEP]) {
            if let Some(text) = var(name) {
                let v = text
                    .trim()
                    .parse::<usize>()
                    .map_err(|_| err(format!("{name} {text:?} is not a whole number")))?;
                *slot = Some(v);
            }
        }
        let [id, count, min, max, step] = values;
        let Some(id) = id else {
            return match [COUNT, MIN, MAX, STEP]
                .into_iter()
                .find(|&n| var(n).is_some())
            {
                None => Ok(None),
                Some(name) => Err(err(format!("{name} is set but {ID} is not"))),
            };
        };
        let (min, step) = (min.unwrap_or(0), step.unwrap_or(1));
        if step == 0 {
            return Err(err(format!("{STEP} is 0")));
        }
        let offset = id
            .checked_sub(min)
            .ok_or_else(|| err(format!("{ID} {id} is below {MIN} {min}")))?;
        if offset % step != 0 {
            return Err(err(format!(
                "{ID} {id} is not {MIN} {min} plus a multiple of {STEP} {step}"
            )));
        }
        // The number of tasks from the maximum, if set.
        let from_max = match max {
            None => None,
            Some(max) => {
                let span = max
                    .checked_sub(min)
                    .ok_or_else(|| err(format!("{MAX} {max} is below {MIN} {min}")))?;
                if span % step != 0 || id > max {
                    return Err(err(format!(
                        "{ID} {id}, {MIN} {min}, {MAX} {max} and {STEP} {step} are not one \
                         array: the id and the maximum must be the minimum plus multiples \
                         of the step, the id at most the maximum"
                    )));
                }
                Some(span / step + 1)
            }
        };
        let count = match (count, from_max) {
            (Some(c), Some(m)) if c != m => {
                return Err(err(format!(
                    "{COUNT} {c} is not the number of tasks from {MIN} {} to {MAX} {} by \
                     {STEP} {step} ({m}): an array with gaps (a list of ids) cannot be \
                     sharded by its ids; give --shard I/N",
                    min,
                    max.unwrap_or_default()
                )))
            }
            (Some(c), _) => c,
            (None, Some(m)) => m,
            (None, None) => return Err(err(format!("{ID} is set but neither {COUNT} nor {MAX}"))),
        };
        let index = offset / step;
        if index >= count {
            return Err(err(format!(
                "{ID} {id} is task {index} from {MIN} {min} by {STEP} {step}, not below \
                 {COUNT} {count}"
            )));
        }
        Shard::new(index, count)
            .map(Some)
            .map_err(|e| err(e.message))
    }

    /// Whether the input `path` belongs to this shard (by the hash of its stem).
    pub fn contains(&self, path: &Path) -> bool {
        self.count <= 1 || stable_hash(stem_bytes(path)) % self.count as u64 == self.index as u64
    }

    /// The report's file name: `report.json`, or `report.I-of-N.json`.
    pub fn report_name(&self) -> String {
        if self.count <= 1 {
            "report.json".into()
        } else {
            format!("report.{}-of-{}.json", self.index, self.count)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Slurm array variable: its name less `SLURM_ARRAY_TASK_`, and its value.
    type Var<'a> = (&'a str, &'a str);

    /// `Shard::from_slurm` of the variables `vars`.
    fn slurm(vars: &[Var]) -> Result<Option<Shard>, ShardError> {
        Shard::from_slurm(|k| {
            vars.iter()
                .find(|(n, _)| format!("SLURM_ARRAY_TASK_{n}") == k)
                .map(|(_, v)| v.to_string())
        })
    }

    #[test]
    fn a_stepped_array_maps_its_ids_to_consecutive_shards() {
        // sbatch --array=0-12:4, with and without the count.
        for id in [0, 4, 8, 12] {
            let id = id.to_string();
            let all = [
                ("ID", id.as_str()),
                ("MIN", "0"),
                ("MAX", "12"),
                ("STEP", "4"),
                ("COUNT", "4"),
            ];
            let want = Shard::new(id.parse::<usize>().unwrap() / 4, 4).unwrap();
            assert_eq!(slurm(&all).unwrap(), Some(want));
            assert_eq!(slurm(&all[..4]).unwrap(), Some(want));
        }
        // --array=1-3 and the old pair of variables.
        let one = [("ID", "3"), ("MIN", "1"), ("MAX", "3"), ("COUNT", "3")];
        assert_eq!(slurm(&one).unwrap(), Some(Shard::new(2, 3).unwrap()));
        let pair = [("ID", "1"), ("COUNT", "3")];
        assert_eq!(slurm(&pair).unwrap(), Some(Shard::new(1, 3).unwrap()));
        assert_eq!(slurm(&[]).unwrap(), None);
    }

    #[test]
    fn an_inconsistent_array_is_refused_naming_the_variables() {
        let cases: [(&[Var], &[&str]); 8] = [
            (
                &[("ID", "5"), ("MIN", "0"), ("STEP", "4"), ("COUNT", "4")],
                &["SLURM_ARRAY_TASK_ID 5", "SLURM_ARRAY_TASK_STEP 4"],
            ),
            (
                &[
                    ("ID", "4"),
                    ("MIN", "0"),
                    ("MAX", "12"),
                    ("STEP", "4"),
                    ("COUNT", "3"),
                ],
                &["SLURM_ARRAY_TASK_COUNT 3", "(4)", "--shard"],
            ),
            (
                &[("ID", "16"), ("MIN", "0"), ("MAX", "12"), ("STEP", "4")],
                &["SLURM_ARRAY_TASK_ID 16", "SLURM_ARRAY_TASK_MAX 12"],
            ),
            (
                &[("ID", "4"), ("MIN", "0"), ("MAX", "10"), ("STEP", "4")],
                &["SLURM_ARRAY_TASK_MAX 10"],
            ),
            (
                &[("ID", "4"), ("STEP", "0"), ("COUNT", "4")],
                &["SLURM_ARRAY_TASK_STEP is 0"],
            ),
            (
                &[("ID", "8"), ("STEP", "4"), ("COUNT", "2")],
                &["task 2", "SLURM_ARRAY_TASK_COUNT 2"],
            ),
            (&[("ID", "1")], &["neither SLURM_ARRAY_TASK_COUNT"]),
            (
                &[("MIN", "0")],
                &["SLURM_ARRAY_TASK_MIN is set but SLURM_ARRAY_TASK_ID"],
            ),
        ];
        for (vars, needles) in cases {
            let e = slurm(vars).unwrap_err().to_string();
            for n in needles {
                assert!(e.contains(n), "{vars:?}: {e:?} lacks {n:?}");
            }
        }
        let e = slurm(&[("ID", "x"), ("COUNT", "2")])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("SLURM_ARRAY_TASK_ID \"x\" is not a whole number"),
            "{e}"
        );
    }
}
