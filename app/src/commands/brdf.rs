use anyhow::Result;
use crate::cli::BrdfArgs;
pub fn run(_args: &BrdfArgs) -> Result<()> { anyhow::bail!("temporarily unavailable") }
