//! Which runs of a sweep this process flies: shard K of N, every N-th run
//! from the K-th, given as `K/N` or taken from a Slurm job array.

use crate::error::{Context, Result, bail};

/// Shard `k` of `n` (1 ≤ k ≤ n): the runs i with i mod n = k − 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, from 1.
    pub k: usize,
    /// Of how many.
    pub n: usize,
}

impl Shard {
    /// Every run.
    pub const WHOLE: Shard = Shard { k: 1, n: 1 };

    /// Whether run `i` (from 0) is in this shard.
    pub fn holds(self, i: usize) -> bool {
        i % self.n == self.k - 1
    }

    /// `K/N`, or `slurm`: K and N from the Slurm job array the process
    /// runs in.
    pub fn parse(s: &str) -> Result<Self> {
        let (k, n) = parse_shard(s)?;
        Ok(Self { k, n })
    }
}

/// The shard of a Slurm job array: task `SLURM_ARRAY_TASK_ID` of the
/// array `SLURM_ARRAY_TASK_MIN..=SLURM_ARRAY_TASK_MAX` (any first index,
/// `--array=0-3` or `1-4`; a step such as `0-6:2` is refused, since its
/// tasks would not cover every shard).
fn slurm_shard(var: impl Fn(&str) -> Option<String>) -> Result<(usize, usize)> {
    let get = |name: &str| -> Result<usize> {
        let v = var(name).with_context(|| {
            format!("--shard slurm: {name} is not set; run it inside `sbatch --array=…`")
        })?;
        v.trim()
            .parse()
            .with_context(|| format!("--shard slurm: {name} = {v:?} is not an index"))
    };
    let (id, min, max) = (
        get("SLURM_ARRAY_TASK_ID")?,
        get("SLURM_ARRAY_TASK_MIN")?,
        get("SLURM_ARRAY_TASK_MAX")?,
    );
    if let Some(step) = var("SLURM_ARRAY_TASK_STEP")
        && step.trim() != "1"
    {
        bail!("--shard slurm: the array's step is {step}; give a contiguous --array such as 0-7");
    }
    if let Some(count) = var("SLURM_ARRAY_TASK_COUNT")
        && count.trim().parse::<usize>().ok() != Some(max.saturating_sub(min) + 1)
    {
        bail!(
            "--shard slurm: the array has {count} tasks from {min} to {max}; give a contiguous --array such as 0-7"
        );
    }
    if id < min || id > max {
        bail!("--shard slurm: SLURM_ARRAY_TASK_ID {id} is outside {min}..{max}");
    }
    Ok((id - min + 1, max - min + 1))
}

fn parse_shard(s: &str) -> Result<(usize, usize)> {
    if s == "slurm" {
        return slurm_shard(|name| std::env::var(name).ok());
    }
    let (k, n) = s.split_once('/').context("--shard K/N")?;
    let (k, n): (usize, usize) = (
        k.parse().context("--shard K/N: K")?,
        n.parse().context("--shard K/N: N")?,
    );
    if n == 0 || k == 0 || k > n {
        bail!("--shard {s}: need 1 <= K <= N");
    }
    Ok((k, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--shard K/N` syntax; that the shards partition the runs is tested
    /// end to end (`tests/cli/sweep.rs`).
    #[test]
    fn shard_syntax() {
        assert_eq!(parse_shard("2/3").unwrap(), (2, 3));
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |name: &str| {
                pairs
                    .iter()
                    .find(|(k, _)| *k == name)
                    .map(|(_, v)| (*v).to_owned())
            }
        };
        let array = [
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        for id in 0..4usize {
            let mut vars = array.to_vec();
            let ids = ["0", "1", "2", "3"];
            vars.push(("SLURM_ARRAY_TASK_ID", ids[id]));
            let vars: &'static [(&str, &str)] = Box::leak(vars.into_boxed_slice());
            assert_eq!(slurm_shard(env(vars)).unwrap(), (id + 1, 4));
        }
        assert!(slurm_shard(env(&[("SLURM_ARRAY_TASK_ID", "2")])).is_err());
        assert!(
            slurm_shard(env(&[
                ("SLURM_ARRAY_TASK_ID", "2"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_MAX", "6"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
            ]))
            .is_err()
        );
        assert!(
            parse_shard("0/3").is_err() && parse_shard("4/3").is_err() && parse_shard("x").is_err()
        );
    }

    #[test]
    fn a_shard_holds_every_nth_run() {
        let s = Shard::parse("2/3").unwrap();
        let held: Vec<usize> = (0..7).filter(|&i| s.holds(i)).collect();
        assert_eq!(held, [1, 4]);
        assert!((0..7).all(|i| Shard::WHOLE.holds(i)));
    }
}
