mod analyze;
mod simulate;
