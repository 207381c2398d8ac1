//! Bytes on the wire: the media types and which answers offer which
//! ([`media`]), the bytes a value takes in each ([`size`]), the CSV encoding
//! of a table ([`csv`]), the one column table of the column answers
//! ([`table`]), its Arrow IPC encoding and the decoder of request streams
//! ([`arrow`]), and the guard that checks a request stream against the bytes
//! present before `arrow-ipc` reads it ([`arrow_framing`]).

pub mod arrow;
pub mod arrow_framing;
pub mod csv;
pub mod media;
pub mod size;
pub mod table;
