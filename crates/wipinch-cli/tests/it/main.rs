mod analyze;
mod classify;
