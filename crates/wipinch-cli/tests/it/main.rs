mod analyze;
mod percept;
