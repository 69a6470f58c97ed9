//! The `.rrd` file sink of [`crate::RecordingSink::File`]: the SDK's own encoder (the same
//! messages, header, footer and manifest as `RecordingStream::save`), run on a writer thread of
//! its own, writing through a 1 MiB buffer and **without lz4 compression** (with it for
//! [`crate::RecordingSink::CompressedFile`], as the SDK's `FileSink` writes).
//!
//! Why not the SDK's `FileSink`: it always compresses, and in the recording benchmark lz4 was the
//! largest single cost of a recording (about 70 % of the writer thread and a quarter of all the
//! CPU time the recording adds; docs/performance.md, "Recording", session 14). The file is larger
//! and reads the same: every message of an `.rrd` says whether it is compressed, and Rerun's
//! decoder and viewer read both.
//!
//! Errors of the writer (a full disk, an encoding error) are kept and returned by
//! [`RrdFileSink::flush_blocking`] and by [`WriterStatus::result`] after the sink is dropped,
//! so a failed write is never reported as a finished recording.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use re_sdk::external::re_log_encoding::{Encoder, EncodingOptions};
use re_sdk::log::LogMsg;
use re_sdk::sink::{LogSink, SinkFlushError};

/// Messages queued before `send` blocks (back-pressure on the recording threads).
const QUEUE: usize = 1024;

/// Bytes buffered before a write to the file.
const BUFFER: usize = 1 << 20;

enum Command {
    Send(LogMsg),
    Flush(SyncSender<Result<(), String>>),
}

/// The writer's first error, shared between the sink and its owner.
#[derive(Debug, Clone, Default)]
pub struct WriterStatus(Arc<Mutex<Option<String>>>);

impl WriterStatus {
    /// `Err` with the writer's first error, if it had one.
    pub fn result(&self) -> Result<(), String> {
        match self.0.lock() {
            Ok(slot) => slot.clone().map_or(Ok(()), Err),
            Err(_) => Err("the .rrd writer thread panicked".to_string()),
        }
    }

    fn set(&self, message: String) {
        if let Ok(mut slot) = self.0.lock() {
            slot.get_or_insert(message);
        }
    }
}

/// A Rerun log sink writing an uncompressed `.rrd` file (see the module).
pub struct RrdFileSink {
    tx: Mutex<Option<SyncSender<Command>>>,
    writer: Mutex<Option<JoinHandle<()>>>,
    status: WriterStatus,
}

impl RrdFileSink {
    /// Creates (truncates) `path` and starts its writer thread; `compress`: lz4 every message.
    /// Returns the sink and its status (which stays readable after the sink is dropped).
    /// Errors: the file cannot be created, the stream header cannot be written, or the thread
    /// cannot start.
    pub fn create(path: &Path, compress: bool) -> Result<(RrdFileSink, WriterStatus), String> {
        let file =
            File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        let encoder = Encoder::new_eager(
            re_build_info::CrateVersion::LOCAL,
            if compress {
                EncodingOptions::PROTOBUF_COMPRESSED
            } else {
                EncodingOptions::PROTOBUF_UNCOMPRESSED
            },
            BufWriter::with_capacity(BUFFER, file),
        )
        .map_err(|e| format!("cannot start the .rrd stream in {}: {e}", path.display()))?;
        let (tx, rx) = sync_channel(QUEUE);
        let status = WriterStatus::default();
        let thread_status = status.clone();
        let target = path.display().to_string();
        let writer = std::thread::Builder::new()
            .name("rrd_writer".into())
            .spawn(move || write_all(encoder, &rx, &thread_status, &target))
            .map_err(|e| format!("cannot start the .rrd writer thread: {e}"))?;
        Ok((
            RrdFileSink {
                tx: Mutex::new(Some(tx)),
                writer: Mutex::new(Some(writer)),
                status: status.clone(),
            },
            status,
        ))
    }

    fn queue(&self, command: Command) -> bool {
        let tx = self.tx.lock().ok().and_then(|tx| tx.clone());
        tx.is_some_and(|tx| tx.send(command).is_ok())
    }
}

/// The writer thread: encodes every message in order, answers flushes, and at the end writes
/// the footer and flushes the file. After the first error it keeps draining the queue (so the
/// senders never block) but writes nothing more.
fn write_all(
    mut encoder: Encoder<BufWriter<File>>,
    rx: &Receiver<Command>,
    status: &WriterStatus,
    target: &str,
) {
    let mut failed = false;
    for command in rx {
        match command {
            Command::Send(msg) => {
                if !failed && let Err(e) = encoder.append(&msg) {
                    status.set(format!("cannot write to {target}: {e}"));
                    failed = true;
                }
            }
            Command::Flush(done) => {
                let result = if failed {
                    status.result()
                } else {
                    encoder
                        .flush_blocking()
                        .map_err(|e| format!("cannot flush {target}: {e}"))
                };
                let _ = done.send(result);
            }
        }
    }
    if failed {
        return;
    }
    let ended = encoder
        .finish()
        .map_err(|e| e.to_string())
        .and_then(|()| encoder.into_inner().map_err(|e| e.to_string()))
        .and_then(|mut w| w.flush().map_err(|e| e.to_string()));
    if let Err(e) = ended {
        status.set(format!("cannot finish {target}: {e}"));
    }
}

impl LogSink for RrdFileSink {
    fn send(&self, msg: LogMsg) {
        if !self.queue(Command::Send(msg)) {
            self.status
                .set("the .rrd writer thread stopped early".to_string());
        }
    }

    fn flush_blocking(&self, timeout: Duration) -> Result<(), SinkFlushError> {
        let (done, answer) = sync_channel(1);
        if !self.queue(Command::Flush(done)) {
            return Err(SinkFlushError::failed(
                self.status
                    .result()
                    .err()
                    .unwrap_or_else(|| "the .rrd writer thread stopped early".to_string()),
            ));
        }
        match answer.recv_timeout(timeout) {
            Ok(result) => result.map_err(SinkFlushError::failed),
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => Err(SinkFlushError::Timeout),
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => Err(SinkFlushError::failed(
                "the .rrd writer thread stopped early",
            )),
        }
    }

    fn defers_finalization_to_shutdown(&self) -> bool {
        true
    }
}

impl Drop for RrdFileSink {
    /// Closes the queue and waits for the writer to write the footer.
    fn drop(&mut self) {
        if let Ok(mut tx) = self.tx.lock() {
            tx.take();
        }
        let writer = self.writer.lock().ok().and_then(|mut w| w.take());
        if let Some(writer) = writer
            && writer.join().is_err()
        {
            self.status
                .set("the .rrd writer thread panicked".to_string());
        }
    }
}

impl std::fmt::Debug for RrdFileSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RrdFileSink").finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use re_sdk::RecordingStreamBuilder;
    use re_sdk_types::archetypes::Scalars;

    fn stream_into(sink: RrdFileSink) -> re_sdk::RecordingStream {
        let stream = RecordingStreamBuilder::new("paleomech_test")
            .send_properties(false)
            .buffered()
            .unwrap();
        stream.set_sink(Box::new(sink));
        stream
    }

    #[test]
    fn a_written_file_decodes_message_for_message() {
        let dir = std::env::temp_dir().join(format!("paleomech-rrd-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for compress in [false, true] {
            let path = dir.join(format!("ok-{compress}.rrd"));
            let (sink, status) = RrdFileSink::create(&path, compress).unwrap();
            let stream = stream_into(sink);
            for k in 0..5 {
                stream.set_time_sequence("tick", k);
                stream
                    .log("plots/x", &Scalars::single(k as f64 * 0.5))
                    .unwrap();
            }
            stream.flush_blocking().unwrap();
            stream.disconnect();
            status.result().unwrap();
            let file = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
            let mut values = Vec::new();
            for msg in re_log_encoding::DecoderApp::decode_lazy(file) {
                if let LogMsg::ArrowMsg(_, arrow) = msg.unwrap() {
                    let chunk = re_sdk::log::Chunk::from_arrow_msg(&arrow).unwrap();
                    if chunk.entity_path().to_string() == "/plots/x" {
                        for s in chunk.iter_slices::<f64>(Scalars::descriptor_scalars().component) {
                            values.extend_from_slice(s);
                        }
                    }
                }
            }
            assert_eq!(values, [0.0, 0.5, 1.0, 1.5, 2.0]);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_full_disk_is_an_error_not_a_finished_recording() {
        // Every write to /dev/full fails with "no space left on device".
        let (sink, status) = RrdFileSink::create(Path::new("/dev/full"), false).unwrap();
        let stream = stream_into(sink);
        stream.log("plots/x", &Scalars::single(1.0)).unwrap();
        let flushed = stream.flush_blocking();
        stream.disconnect();
        assert!(flushed.is_err(), "{flushed:?}");
        let err = status.result().unwrap_err();
        assert!(err.contains("/dev/full"), "{err}");
    }
}
