//! State on disk: LIGGGHTS granular data files (`read_data`, `write_data`) and eepa-dem's own
//! restart files (`write_restart`, `read_restart`).

pub mod data_file;
pub mod restart;
