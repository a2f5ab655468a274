//! Properties of the adapter client's wire protocol against a fake element: whatever bytes the
//! element sends back (arbitrary, malformed, truncated, a stream that goes silent), every step
//! ends in `Ok` or an error that names the step and the problem, never a panic or a hang; every
//! message the client puts on the wire is whole and finite; a well-behaved element's replies
//! are taken exactly. A proptest harness on the stable toolchain, quick enough for the
//! ordinary test run (the in-memory element cannot block; the loopback one goes silent for one
//! step timeout of 50 ms).

use std::cell::RefCell;
use std::io::{ErrorKind, Read, Write};
use std::net::TcpListener;
use std::rc::Rc;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use rild_rths::adapter::wire::{ByteOrder, action, sizes};
use rild_rths::adapter::{AdapterClient, AdapterError, AdapterSettings, LinkNodes};

/// How the fake element's stream behaves once its scripted bytes run out.
#[derive(Clone, Copy, Debug)]
enum End {
    /// The connection closes (`read` returns 0).
    Close,
    /// The read times out, as a socket with a read timeout does.
    Silent,
    /// The connection is reset.
    Reset,
}

/// What the client wrote, shared with the test (the client owns the stream).
type Written = Rc<RefCell<Vec<u8>>>;

/// An element that answers with scripted bytes, in reads of scripted sizes.
struct FakeElement {
    reply: Vec<u8>,
    chunks: Vec<usize>,
    read_at: usize,
    reads: usize,
    end: End,
    written: Written,
}

impl Read for FakeElement {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.read_at >= self.reply.len() {
            return match self.end {
                End::Close => Ok(0),
                End::Silent => Err(ErrorKind::WouldBlock.into()),
                End::Reset => Err(ErrorKind::ConnectionReset.into()),
            };
        }
        let chunk = self.chunks[self.reads % self.chunks.len()];
        self.reads += 1;
        let n = chunk.min(buf.len()).min(self.reply.len() - self.read_at);
        buf[..n].copy_from_slice(&self.reply[self.read_at..self.read_at + n]);
        self.read_at += n;
        Ok(n)
    }
}

impl Write for FakeElement {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.written.borrow_mut().extend_from_slice(buf);
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// An element that does what `Adapter.cpp` does: on a force request it reports the deformation
/// of its next history sample and the force `q = k·(d − c)` it applied there, `c` being the
/// control deformation of the client's last trial response.
struct HonestElement {
    nodes: LinkNodes,
    order: ByteOrder,
    stiffness: f64,
    history: Vec<f64>,
    step: usize,
    pending: Vec<u8>,
    written: Written,
}

impl HonestElement {
    /// The doubles of the client's last whole message but one (the trial response before the
    /// force request).
    fn last_trial(&self) -> Vec<f64> {
        let (_, data_size) = sizes(self.nodes.basic_dof());
        let written = self.written.borrow();
        let messages: Vec<&[u8]> = written[44..].chunks_exact(8 * data_size).collect();
        let trial = messages[messages.len() - 2];
        trial.chunks_exact(8).map(|c| self.order.f64_from(c.try_into().unwrap())).collect()
    }
}

impl Read for HonestElement {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.pending.is_empty() {
            let trial = self.last_trial();
            assert_eq!(trial[0], action::SET_TRIAL_RESPONSE);
            let x = self.history[self.step];
            self.step += 1;
            let (_, data_size) = sizes(self.nodes.basic_dof());
            let mut reply = vec![0.0; data_size];
            match self.nodes {
                LinkNodes::One => {
                    reply[0] = x;
                    reply[1] = -self.stiffness * (x - trial[1]);
                }
                LinkNodes::Two => {
                    // The lower node moves too: the link's deformation is what counts.
                    let (ui, uj) = (0.25, 0.25 + x);
                    let dj = (uj - trial[2]) - (ui - trial[1]);
                    reply[..4].copy_from_slice(&[ui, uj, self.stiffness * dj, -self.stiffness * dj]);
                }
            }
            self.pending = reply.iter().flat_map(|v| self.order.f64_bytes(*v)).collect();
        }
        let n = buf.len().min(self.pending.len());
        buf[..n].copy_from_slice(&self.pending[..n]);
        self.pending.drain(..n);
        Ok(n)
    }
}

impl Write for HonestElement {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.written.borrow_mut().extend_from_slice(buf);
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn settings(nodes: LinkNodes, order: ByteOrder, stiffness: f64) -> AdapterSettings {
    AdapterSettings {
        nodes,
        byte_order: order,
        stiffness_n_per_m: stiffness,
        step_timeout_s: 0.05,
        ..AdapterSettings::default()
    }
}

fn nodes() -> impl Strategy<Value = LinkNodes> {
    prop_oneof![Just(LinkNodes::One), Just(LinkNodes::Two)]
}

fn order() -> impl Strategy<Value = ByteOrder> {
    prop_oneof![Just(ByteOrder::Little), Just(ByteOrder::Big)]
}

fn end() -> impl Strategy<Value = End> {
    prop_oneof![Just(End::Close), Just(End::Silent), Just(End::Reset)]
}

/// Any double, the special ones often.
fn any_double() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE / 4.0),
        -1e6..1e6_f64,
        any::<f64>(),
    ]
}

/// Any positive stiffness, subnormal and huge ones included (the settings refuse some).
fn stiffness() -> impl Strategy<Value = f64> {
    prop_oneof![
        1e-3..1e6_f64,
        Just(1000.0),
        Just(1e-320),
        Just(f64::MIN_POSITIVE),
        any::<f64>().prop_filter_map("positive", |k| (k > 0.0).then_some(k)),
        (-320_i32..308).prop_map(|e| 10_f64.powi(e)),
    ]
}

/// Checks what the client wrote: the sizes `ID`, then whole messages of `dataSize` doubles
/// whose first is an action code and all finite.
fn check_written(written: &[u8], nodes: LinkNodes, order: ByteOrder) -> Result<(), TestCaseError> {
    let (_, data_size) = sizes(nodes.basic_dof());
    prop_assert!(written.len() >= 44, "the sizes ID was not sent whole");
    let messages = &written[44..];
    prop_assert_eq!(messages.len() % (8 * data_size), 0, "a message was cut");
    for message in messages.chunks_exact(8 * data_size) {
        let values: Vec<f64> =
            message.chunks_exact(8).map(|c| order.f64_from(c.try_into().unwrap())).collect();
        prop_assert!(
            [action::SET_TRIAL_RESPONSE, action::GET_FORCE, action::DIE].contains(&values[0]),
            "action {}",
            values[0]
        );
        prop_assert!(
            values.iter().all(|v| v.is_finite()),
            "a non-finite value went over the wire: {values:?}"
        );
    }
    Ok(())
}

/// Every error names its step (from 1) and what went wrong in words.
fn check_error(e: &AdapterError, step: usize) -> Result<(), TestCaseError> {
    prop_assert_eq!(e.step(), step, "{}", e);
    let text = e.to_string();
    prop_assert!(text.starts_with(&format!("step {step}: ")), "{text}");
    let named = ["closed the connection", "not finite", "dropped", "longer than the step timeout", "applied"];
    prop_assert!(named.iter().any(|n| text.contains(n)), "{text}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Arbitrary reply bytes, cut anywhere, in reads of any size, ending in a close, a silence
    /// or a reset: each step is `Ok` or a named error; the run stops at the first error and
    /// every message sent is whole and finite.
    #[test]
    fn any_reply_ends_each_step_in_ok_or_a_named_error(
        nodes in nodes(),
        order in order(),
        stiffness in stiffness(),
        reply in prop::collection::vec(any::<u8>(), 0..200),
        chunks in prop::collection::vec(1_usize..40, 1..6),
        end in end(),
        forces in prop::collection::vec(any_double(), 1..6),
    ) {
        let written = Written::default();
        let element = FakeElement { reply, chunks, read_at: 0, reads: 0, end, written: written.clone() };
        let mut client = match AdapterClient::new(element, &settings(nodes, order, stiffness)) {
            Ok(c) => c,
            Err(e) => {
                prop_assert!(e.to_string().contains("stiffness_n_per_m"), "{e}");
                return Ok(());
            }
        };
        for (i, &force) in forces.iter().enumerate() {
            match client.exchange(force) {
                Ok(d) => prop_assert!(d.is_finite()),
                Err(e) => {
                    check_error(&e, i + 1)?;
                    client.die();
                    break;
                }
            }
        }
        check_written(&written.borrow(), nodes, order)?;
    }

    /// A well-behaved element (it applies `q = k·(d − c)` at deformations of its own): every
    /// step is taken, the deformation is the element's exactly, and the force it reports is the
    /// commanded one within the client's tolerance; any valid stiffness and force, both orders.
    #[test]
    fn a_well_behaved_element_is_followed_exactly(
        nodes in nodes(),
        order in order(),
        stiffness in prop_oneof![1e-30..1e-3_f64, 1e-3..1e6_f64, 1e6..1e30_f64],
        history in prop::collection::vec((-1.0..1.0_f64, -1e6..1e6_f64), 1..6),
    ) {
        let written = Written::default();
        let element = HonestElement {
            nodes,
            order,
            stiffness,
            history: history.iter().map(|h| h.0).collect(),
            step: 0,
            pending: Vec::new(),
            written: written.clone(),
        };
        let mut client = AdapterClient::new(element, &settings(nodes, order, stiffness)).unwrap();
        for (step, &(deformation, force)) in history.iter().enumerate() {
            match client.exchange(force) {
                Ok(d) => prop_assert!(
                    (d - deformation).abs() <= 1e-15,
                    "step {}: deformation {} for {}", step + 1, d, deformation
                ),
                Err(e) => prop_assert!(false, "step {}: {}", step + 1, e),
            }
        }
        client.finish(0.0).unwrap();
        check_written(&written.borrow(), nodes, order)?;
    }
}

/// The loopback element that accepts, reads the sizes, sends `reply` and then says nothing:
/// the step ends within the step timeout (plus slack), never waits longer.
#[test]
fn an_element_that_goes_silent_mid_reply_trips_within_the_step_timeout() {
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(12));
    let strategy = (nodes(), prop::collection::vec(any::<u8>(), 0..40));
    runner
        .run(&strategy, |(nodes, reply)| {
            let listener = TcpListener::bind("127.0.0.1:0").unwrap();
            let port = listener.local_addr().unwrap().port();
            let server = std::thread::spawn(move || {
                let (mut s, _) = listener.accept().unwrap();
                let mut id = [0u8; 44];
                s.read_exact(&mut id).unwrap();
                let _ = s.write_all(&reply);
                // Hold the connection open and silent until the client gives up.
                let mut sink = Vec::new();
                let _ = s.read_to_end(&mut sink);
                sink
            });
            let mut s = settings(nodes, ByteOrder::Little, 1000.0);
            s.port = port;
            let mut client = AdapterClient::connect(&s).unwrap();
            let start = Instant::now();
            let mut outcome = Ok(0.0);
            for _ in 0..4 {
                outcome = client.exchange(1.0);
                if outcome.is_err() {
                    break;
                }
            }
            let took = start.elapsed();
            client.die();
            client.shutdown();
            let sink = server.join().unwrap();
            let e = outcome.expect_err("a silent element cannot complete four steps");
            check_error(&e, e.step())?;
            // Each completed step took at most one timeout; the failed one at most 1.1 of it.
            prop_assert!(took < Duration::from_millis(50 * 4 + 100), "{took:?}");
            // The element was told to stop.
            let (_, data_size) = sizes(nodes.basic_dof());
            let die = ByteOrder::Little.f64_bytes(action::DIE);
            prop_assert!(sink.chunks_exact(8 * data_size).any(|m| m[..8] == die), "no DIE sent");
            Ok(())
        })
        .unwrap();
}
