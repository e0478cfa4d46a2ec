// motiond: the motion gRPC server. See --help, proto/motion/v1/motion.proto
// and server/README.md.
#include <pthread.h>
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <malloc.h>

#include <absl/synchronization/mutex.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "core/mocap/naming/marker_mapping.h"
#include "core/parallel/thread_pool.h"
#include "core/tensor/storage.h"
#include "server/json_log_format.h"
#include "server/server.h"
#include "server/text_log_format.h"

namespace {

std::string read_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(std::string("cannot read ") + what + " '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}

// Everything the command line sets: the server's options and the values
// main() turns into them.
struct CommandLine {
  motion::server::ServerOptions options;
  int threads = 0;
  double grace_s = 10;
  std::string token_file, cert_file, key_file, aliases_file;
  bool log_json = false;
  std::string log_level = "info";
  std::string version_policy = "latest";
  uint32_t buffer_cache_mib = 256, request_memory_mib = 256, in_flight_mib = 256;
  double stream_idle_s = 30, max_connection_age_s = 0, keepalive_s = 60, idle_s = 300;
  double http_request_timeout_s = 10;
  int malloc_arenas = 2;
  int64_t max_batch = 1, max_batch_delay_us = 500;
  CommandLine() { options.metrics_listen = "0.0.0.0:9090"; }
};

// Where it listens, which models it serves and with how many threads.
void add_serving_options(CLI::App& app, CommandLine& c) {
  auto& options = c.options;
  app.add_option("--listen", options.listen, "gRPC address HOST:PORT")
      ->envname("MOTIOND_LISTEN")
      ->capture_default_str();
  app.add_option("--metrics-listen", options.metrics_listen, "Prometheus metrics HOST:PORT (empty: off)")
      ->envname("MOTIOND_METRICS_LISTEN")
      ->capture_default_str();
  app.add_option("--http-listen", options.http_listen,
                 "HTTP/JSON API HOST:PORT (POST /v1/classify, /v1/generate, ...; docs/http.md; empty: off)")
      ->envname("MOTIOND_HTTP_LISTEN")
      ->capture_default_str();
  app.add_option("--http-threads", options.http_threads, "HTTP/JSON connections served at once")
      ->envname("MOTIOND_HTTP_THREADS")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--http-request-timeout", c.http_request_timeout_s,
                 "seconds an HTTP/JSON connection may take to send a request (slower ones are closed)")
      ->envname("MOTIOND_HTTP_REQUEST_TIMEOUT")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  app.add_option("--model-root", options.service.model_root, "model repository: <root>/<model>/<version>/model.ckpt")
      ->envname("MOTIOND_MODEL_ROOT")
      ->required();
  app.add_option("--version-policy", c.version_policy,
                 "versions that serve for model folders without a policy in their versions.json: latest, latest:N "
                 "or specific:V[,V...]")
      ->envname("MOTIOND_VERSION_POLICY")
      ->capture_default_str();
  app.add_option("--default-label", options.versions.default_label,
                 "requests that name no version get the version with this label when it serves (else the newest "
                 "the policy serves)")
      ->envname("MOTIOND_DEFAULT_LABEL")
      ->capture_default_str();
  app.add_option("--data-root", options.service.data_root, "Train datasets must be folders under this one")
      ->envname("MOTIOND_DATA_ROOT");
  app.add_option("--threads", c.threads, "engine worker threads (0: all cores)")
      ->envname("MOTIOND_THREADS")
      ->check(CLI::Range(0, 256));
  app.add_option("--request-workers", options.service.request_workers,
                 "threads that run Classify and Generate from a bounded queue of --max-in-flight requests "
                 "(0: as many as engine threads)")
      ->envname("MOTIOND_REQUEST_WORKERS")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  app.add_option("--max-batch", c.max_batch,
                 "Classify and Generate: concurrent requests for the same models and version run as one batch "
                 "of up to this many sequences or motions (1: every request alone); a model's versions.json "
                 "\"batching\" overrides it")
      ->envname("MOTIOND_MAX_BATCH")
      ->check(CLI::Range(int64_t{1}, motion::kMaxBatchSetting))
      ->capture_default_str();
  app.add_option("--max-batch-delay-us", c.max_batch_delay_us,
                 "the longest a batch waits for more requests once its first has arrived (with --max-batch > 1; it "
                 "stops waiting as soon as none is on its way), in microseconds")
      ->envname("MOTIOND_MAX_BATCH_DELAY_US")
      ->check(CLI::Range(int64_t{0}, motion::kMaxBatchDelaySettingUs))
      ->capture_default_str();
  app.add_flag("--inline-requests", options.service.inline_requests,
               "run Classify and Generate on gRPC's own callback threads instead of the queue: no hand-off "
               "(lower latency), but requests waiting for a thread are not bounded by --max-in-flight and "
               "health checks wait behind the engine")
      ->envname("MOTIOND_INLINE_REQUESTS");
  app.add_option("--buffer-cache-mib", c.buffer_cache_mib,
                 "MiB of freed tensor buffers kept for reuse (bounds memory with many trial sizes)")
      ->check(CLI::Range(0u, 65536u))
      ->capture_default_str()
      ->envname("MOTIOND_BUFFER_CACHE_MIB");
  app.add_option("--malloc-arenas", c.malloc_arenas,
                 "glibc malloc arenas (M_ARENA_MAX; 0: glibc's default of 8 per core). Few arenas keep "
                 "resident memory flat under many concurrent calls; MALLOC_ARENA_MAX in the environment wins")
      ->envname("MOTIOND_MALLOC_ARENAS")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
}

// What one request, one stream and all requests together may cost.
void add_limit_options(CLI::App& app, CommandLine& c) {
  auto& options = c.options;
  app.add_option("--max-message-bytes", options.max_message_bytes, "largest gRPC message")
      ->envname("MOTIOND_MAX_MESSAGE_BYTES")
      ->check(CLI::Range(1024, 1 << 30))
      ->capture_default_str();
  app.add_option("--max-frames", options.service.limits.max_frames, "frames per sequence")
      ->check(CLI::Range(1u, 10000000u))
      ->capture_default_str();
  app.add_option("--max-sequences", options.service.limits.max_sequences, "sequences per Classify request")
      ->check(CLI::Range(1u, 100000u))
      ->capture_default_str();
  app.add_option("--max-count", options.service.limits.max_count, "motions per Generate request")
      ->check(CLI::Range(1u, 100000u))
      ->capture_default_str();
  app.add_option("--max-in-flight", options.service.max_in_flight,
                 "requests handled at once; more get RESOURCE_EXHAUSTED")
      ->check(CLI::Range(1u, 10000u))
      ->capture_default_str();
  app.add_option("--max-in-flight-mib", c.in_flight_mib,
                 "MiB of Classify and Generate requests waiting or running; a request that would exceed it gets "
                 "RESOURCE_EXHAUSTED (one request is always admitted)")
      ->envname("MOTIOND_MAX_IN_FLIGHT_MIB")
      ->check(CLI::Range(1u, 65536u))
      ->capture_default_str();
  app.add_option("--max-request-memory-mib", c.request_memory_mib,
                 "working memory one Classify or Generate request may need, computed from its fields before "
                 "any work; larger requests get INVALID_ARGUMENT naming the fields")
      ->envname("MOTIOND_MAX_REQUEST_MEMORY_MIB")
      ->check(CLI::Range(1u, 65536u))
      ->capture_default_str();
  app.add_option("--max-frame-rate", options.service.limits.max_frame_rate_hz, "Classify frame_rate_hz (Hz)")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  app.add_option("--max-streams", options.service.max_streams,
                 "ClassifyStream calls open at once; more get RESOURCE_EXHAUSTED")
      ->envname("MOTIOND_MAX_STREAMS")
      ->check(CLI::Range(1u, 10000u))
      ->capture_default_str();
  app.add_option("--stream-buffer-frames", options.service.stream_buffer_frames,
                 "frames one ClassifyStream may buffer (a carry with its 2 s pre-roll); a longer carry ends the "
                 "stream with RESOURCE_EXHAUSTED")
      ->envname("MOTIOND_STREAM_BUFFER_FRAMES")
      ->check(CLI::Range(int64_t{1000}, int64_t{10000000}))
      ->capture_default_str();
  app.add_option("--stream-idle-timeout", c.stream_idle_s,
                 "seconds a ClassifyStream may go without a chunk before it ends with DEADLINE_EXCEEDED")
      ->envname("MOTIOND_STREAM_IDLE_TIMEOUT")
      ->check(CLI::Range(0.01, 86400.0))
      ->capture_default_str();
}

// Connections: TLS, keepalive, ages, draining.
void add_connection_options(CLI::App& app, CommandLine& c) {
  auto& options = c.options;
  app.add_option("--tls-cert", c.cert_file, "PEM certificate chain (with --tls-key: serve TLS)")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", c.key_file, "PEM private key")->check(CLI::ExistingFile);
  app.add_option("--max-connection-age", c.max_connection_age_s,
                 "seconds before a client connection is asked to reconnect (GOAWAY; in-flight calls finish), "
                 "so load balancing finds new replicas (0: never)")
      ->envname("MOTIOND_MAX_CONNECTION_AGE")
      ->check(CLI::Range(0.0, 2000000.0))
      ->capture_default_str();
  app.add_option("--keepalive", c.keepalive_s,
                 "seconds of silence before the server pings a connection (dropped after 20 s without an answer; "
                 "0: off)")
      ->envname("MOTIOND_KEEPALIVE")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  app.add_option("--max-connection-idle", c.idle_s, "seconds without calls before a connection gets GOAWAY (0: never)")
      ->envname("MOTIOND_MAX_CONNECTION_IDLE")
      ->check(CLI::Range(0.0, 2000000.0))
      ->capture_default_str();
  app.add_option("--max-concurrent-streams", options.max_concurrent_streams, "calls at once on one connection")
      ->envname("MOTIOND_MAX_CONCURRENT_STREAMS")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--grace", c.grace_s, "seconds to drain in-flight requests on SIGTERM")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
}

// Who may administer it, marker names and logging.
void add_admin_and_log_options(CLI::App& app, CommandLine& c) {
  auto& options = c.options;
  app.add_option("--auth-token-file", c.token_file, "bearer token required for Train and ReloadModels")
      ->envname("MOTIOND_AUTH_TOKEN_FILE")
      ->check(CLI::ExistingFile);
  app.add_flag("--insecure-admin", options.service.insecure_admin,
               "without --auth-token-file, open Train, ReloadModels and UpdateModelVersions to anyone who "
               "reaches the port (otherwise they are refused with PERMISSION_DENIED; SIGHUP still reloads)")
      ->envname("MOTIOND_INSECURE_ADMIN");
  app.add_option("--marker-aliases", c.aliases_file,
                 "Classify: lab marker names -> canonical (lines 'lab_name,canonical_name')")
      ->check(CLI::ExistingFile)
      ->envname("MOTIOND_MARKER_ALIASES");
  app.add_flag("--log-json", c.log_json, "log one JSON object per line")->envname("MOTIOND_LOG_JSON");
  app.add_option("--log-level", c.log_level, "trace, debug, info, warn, error")->capture_default_str();
}

// Signals are taken synchronously by the main thread (serve_until_stopped);
// block them before any other thread exists so every thread inherits the mask.
sigset_t block_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

void set_up_logging(const CommandLine& c) {
  auto logger = spdlog::stderr_color_mt("motiond");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(c.log_level));
  if (c.log_json) {
    spdlog::set_formatter(motion::server::make_json_log_formatter());
  } else {
    spdlog::set_formatter(motion::server::make_text_log_formatter());
  }
}

// Before the engine's and gRPC's threads exist. Measured (docs/benchmarks.md):
// with glibc's default each of some 30 server threads can end up with its own
// arena, and RSS rose 21 % over 3 minutes of load; with 2 it rose 3 %, at the
// same throughput. Returns what was set, for the log.
std::string set_malloc_arenas(int malloc_arenas) {
  if (const char* env = std::getenv("MALLOC_ARENA_MAX")) return std::string(env) + " (MALLOC_ARENA_MAX)";
  if (malloc_arenas <= 0) return "glibc default";
  mallopt(M_ARENA_MAX, malloc_arenas);
  return std::to_string(malloc_arenas);
}

// The server's options from the command line: files read, units converted,
// the engine's thread count and buffer cache set. Throws on a bad value.
motion::server::ServerOptions server_options(const CommandLine& c) {
  motion::server::ServerOptions options = c.options;
  options.versions.default_policy = motion::VersionPolicy::parse(c.version_policy);
  motion::check_label_name(options.versions.default_label);
  if (c.threads > 0) motion::set_num_threads(c.threads);
  options.service.limits.max_request_memory_bytes = uint64_t{c.request_memory_mib} << 20;
  motion::storage_cache_set_limit(std::size_t{c.buffer_cache_mib} << 20);
  if (!c.token_file.empty()) {
    options.service.auth_token = trim(read_file(c.token_file, "token file"));
    if (options.service.auth_token.empty()) throw std::runtime_error("token file '" + c.token_file + "' is empty");
  }
  if (!c.aliases_file.empty()) options.service.marker_aliases = motion::read_marker_aliases_file(c.aliases_file);
  if (!c.cert_file.empty() || !c.key_file.empty()) {
    if (c.cert_file.empty() || c.key_file.empty()) throw std::runtime_error("--tls-cert and --tls-key go together");
    options.tls_cert_pem = read_file(c.cert_file, "TLS certificate");
    options.tls_key_pem = read_file(c.key_file, "TLS key");
  }
  options.max_connection_age_ms = static_cast<int64_t>(c.max_connection_age_s * 1000);
  options.keepalive_time_ms = static_cast<int64_t>(c.keepalive_s * 1000);
  options.max_connection_idle_ms = static_cast<int64_t>(c.idle_s * 1000);
  options.service.max_in_flight_bytes = std::size_t{c.in_flight_mib} << 20;
  options.service.batching.max_batch = static_cast<uint32_t>(c.max_batch);
  options.service.batching.max_delay = std::chrono::microseconds(c.max_batch_delay_us);
  options.service.stream_idle_timeout_ms = static_cast<int64_t>(c.stream_idle_s * 1000);
  options.http_request_timeout_ms = static_cast<int>(c.http_request_timeout_s * 1000);
  return options;
}

// Serves until SIGTERM or SIGINT (then drains for grace_s); SIGHUP reloads the models.
void serve_until_stopped(motion::server::MotionServer& server, const sigset_t& signals, double grace_s) {
  for (;;) {
    int sig = 0;
    if (sigwait(&signals, &sig) != 0) continue;
    if (sig == SIGHUP) {
      spdlog::info("SIGHUP: reloading models");
      server.reload();
      continue;
    }
    spdlog::info("{}: shutting down", sig == SIGTERM ? "SIGTERM" : "SIGINT");
    server.shutdown(std::chrono::milliseconds(static_cast<int64_t>(grace_s * 1000)));
    return;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine c;
  CLI::App app{"motiond: classifies, generates and trains object-transport motions over gRPC"};
  add_serving_options(app, c);
  add_limit_options(app, c);
  add_connection_options(app, c);
  add_admin_and_log_options(app, c);
  CLI11_PARSE(app, argc, argv);

  // gRPC's absl::Mutex checks every lock against a graph of lock orders when the library was built
  // without NDEBUG (Debian's is): a cost on every call that finds nothing in a release server.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  const sigset_t signals = block_signals();
  set_up_logging(c);
  const std::string arenas = set_malloc_arenas(c.malloc_arenas);
  try {
    const motion::server::ServerOptions options = server_options(c);
    motion::server::MotionServer server(options);
    server.start();
    spdlog::info(
        "engine threads {}, auth {}, malloc arenas {}", motion::num_threads(),
        options.service.auth_token.empty()
            ? (options.service.insecure_admin ? "off (--insecure-admin)" : "off (Train and ReloadModels refused)")
            : "bearer token",
        arenas);
    serve_until_stopped(server, signals, c.grace_s);
    return 0;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
