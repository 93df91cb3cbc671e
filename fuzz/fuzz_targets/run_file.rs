//! Run files (`view`, `classify`): an error, or a run the viewer and the classifier read.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(s) = std::str::from_utf8(data)
        && let Ok(run) = wipinch_sim::RunFile::from_json(s)
    {
        if let Ok(view) = wipinch_viz::RunView::new(&run) {
            let _ = wipinch_viz::report_html(&[wipinch_viz::View::Run(Box::new(view))]);
        }
        let _ = run.to_recording();
    }
});
