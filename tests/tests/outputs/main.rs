//! Outputs: study files, tables, figures, the report and the recordings (MCAP, rerun) of a
//! study, written and read back.

mod flutter_study;
mod mcap_recording;
mod rerun_recording;
mod study_file;
mod viz_outputs;
