/* metrics_subscriber: a run's TrainingMetrics straight off DDS, in plain C against Cyclone DDS's C
 * API and the idlc-generated qs::Envelope (proto/envelope.idl): no quadsearch library, no
 * protobuf. It shows the raw route of docs/metrics.md: join the run's domain and partition, read
 * qs/metrics with the writer's QoS, and hand each envelope's payload (a serialised
 * qs.TrainingMetrics) to another program, which decodes it with protobuf, e.g.
 *
 *   CYCLONEDDS_URI=file://$PWD/common/transport/profiles/cyclonedds-local.xml \
 *     build/release/bin/metrics_subscriber --run single-room --count 1 > frames
 *
 * stdout: per sample, the payload's length as 4 bytes little-endian, then the payload.
 * stderr: errors, one line each, and exit status 1.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dds/dds.h>

#include "proto/envelope.h"

#define PROGRAM "metrics_subscriber"
#define TAKE_BATCH 16

static const char kUsage[] =
    "usage: " PROGRAM " --run NAME [--domain D] [--count N] [--timeout S]\n"
    "Reads a run's training metrics (DDS topic qs/metrics, type qs::Envelope) and writes each\n"
    "payload, a serialised qs.TrainingMetrics, to stdout as a 4-byte little-endian length and the\n"
    "bytes (decode one with: protoc --decode=qs.TrainingMetrics proto/metrics.proto).\n"
    "  --run NAME    run id to watch: the DDS partition (required)\n"
    "  --domain D    DDS domain id, 0..230 (default 0, transport.domain_id)\n"
    "  --count N     exit after N samples (default: until SIGINT or SIGTERM)\n"
    "  --timeout S   with --count: exit 1 if the N samples have not arrived after S seconds\n"
    "  --help        this text\n"
    "Cyclone's configuration comes from CYCLONEDDS_URI, as for any Cyclone program: quadsearch's\n"
    "processes discover only peers of their profile, e.g.\n"
    "  CYCLONEDDS_URI=file://$PWD/common/transport/profiles/cyclonedds-local.xml for qs-train's\n"
    "  default 'local' profile (docs/metrics.md).\n";

/* Set by SIGINT / SIGTERM. The wait below wakes every half second to look at it, because no
 * Cyclone call (dds_set_guardcondition included) is async-signal-safe. */
static volatile sig_atomic_t g_stop = 0;

static void OnSignal(int sig) {
  (void)sig;
  g_stop = 1;
}

static void Fail(const char *fmt, ...) {
  va_list args;
  va_start(args, fmt);
  fputs(PROGRAM ": ", stderr);
  vfprintf(stderr, fmt, args);
  fputc('\n', stderr);
  va_end(args);
  exit(1);
}

/* A DDS call's result: the entity or count, or one line naming the call and Cyclone's reason. */
static dds_return_t Check(dds_return_t rc, const char *call) {
  if (rc < 0) Fail("%s: %s (%d)", call, dds_strretcode(rc), (int)rc);
  return rc;
}

/* The same alphabet as quadsearch's ValidateRunId: never a partition wildcard ('*', '?'). */
static int ValidRunId(const char *s) {
  const size_t n = strlen(s);
  if (n < 1 || n > 64) return 0;
  for (size_t i = 0; i < n; ++i) {
    const char c = s[i];
    const int ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
                   c == '_' || c == '-';
    if (!ok) return 0;
  }
  return 1;
}

static unsigned long ParseUnsigned(const char *flag, const char *text, unsigned long lo, unsigned long hi) {
  char *end = NULL;
  errno = 0;
  const unsigned long v = strtoul(text, &end, 10);
  if (text[0] == '\0' || text[0] == '-' || *end != '\0' || errno != 0 || v < lo || v > hi) {
    Fail("%s '%s': must be a whole number in %lu..%lu", flag, text, lo, hi);
  }
  return v;
}

static double ParseSeconds(const char *flag, const char *text) {
  char *end = NULL;
  errno = 0;
  const double v = strtod(text, &end);
  if (text[0] == '\0' || *end != '\0' || errno != 0 || !(v > 0.0) || v > 1e6) {
    Fail("%s '%s': must be a number of seconds above 0", flag, text);
  }
  return v;
}

static void WriteAll(const void *data, size_t size) {
  if (size > 0 && fwrite(data, 1, size, stdout) != size) Fail("writing stdout: %s", strerror(errno));
}

/* One frame: the length in 4 bytes little-endian whatever the host's byte order, then the bytes. */
static void WriteFrame(const dds_sequence_octet *payload) {
  const uint32_t n = payload->_length;
  const unsigned char header[4] = {(unsigned char)(n & 0xff), (unsigned char)((n >> 8) & 0xff),
                                   (unsigned char)((n >> 16) & 0xff), (unsigned char)((n >> 24) & 0xff)};
  WriteAll(header, sizeof header);
  WriteAll(payload->_buffer, n);
  /* Each sample reaches the reading program as it arrives, not when a stdio buffer fills. */
  if (fflush(stdout) != 0) Fail("writing stdout: %s", strerror(errno));
}

int main(int argc, char **argv) {
  const char *run = NULL;
  unsigned long domain = 0, count = 0; /* count 0: no limit */
  double timeout_s = 0.0;              /* 0: wait for ever */
  for (int i = 1; i < argc; ++i) {
    const char *flag = argv[i];
    if (strcmp(flag, "--help") == 0 || strcmp(flag, "-h") == 0) {
      fputs(kUsage, stdout);
      return 0;
    }
    const int takes_value = strcmp(flag, "--run") == 0 || strcmp(flag, "--domain") == 0 ||
                            strcmp(flag, "--count") == 0 || strcmp(flag, "--timeout") == 0;
    if (!takes_value) Fail("unknown argument '%s' (see --help)", flag);
    if (i + 1 >= argc) Fail("%s: needs a value (see --help)", flag);
    const char *value = argv[++i];
    if (strcmp(flag, "--run") == 0) {
      run = value;
    } else if (strcmp(flag, "--domain") == 0) {
      /* 0..230: Cyclone's default port mapping (7400 + 250 * domain + ...) stays below 65536. */
      domain = ParseUnsigned(flag, value, 0, 230);
    } else if (strcmp(flag, "--count") == 0) {
      count = ParseUnsigned(flag, value, 1, 1000000000ul);
    } else {
      timeout_s = ParseSeconds(flag, value);
    }
  }
  if (run == NULL) Fail("--run: required (the run id to watch; see --help)");
  if (!ValidRunId(run)) Fail("--run '%s': a run id is 1..64 characters of [A-Za-z0-9._-]", run);
  if (timeout_s > 0.0 && count == 0) Fail("--timeout: needs --count (the samples to wait for)");
  const char *uri = getenv("CYCLONEDDS_URI");
  if (uri == NULL || uri[0] == '\0') {
    fputs(PROGRAM ": note: CYCLONEDDS_URI is unset: Cyclone's defaults find only processes that use them "
          "too (a run's --profile env); see --help\n", stderr);
  }

  /* A broken pipe is reported as a write error, one line, instead of killing the process. */
  signal(SIGPIPE, SIG_IGN);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  const dds_entity_t participant = Check(dds_create_participant((dds_domainid_t)domain, NULL, NULL), "dds_create_participant");
  /* Every quadsearch topic has the one type qs::Envelope; the topic QoS is Cyclone's default on
   * both sides. */
  const dds_entity_t topic =
      Check(dds_create_topic(participant, &qs_Envelope_desc, "qs/metrics", NULL, NULL), "dds_create_topic(qs/metrics)");

  /* A run's traffic lives in the partition named by its run id (common/transport/qos.cpp
   * PartitionQos), set on the subscriber. */
  dds_qos_t *qos = dds_create_qos();
  if (qos == NULL) Fail("dds_create_qos: out of memory");
  dds_qset_partition1(qos, run);
  const dds_entity_t subscriber = Check(dds_create_subscriber(participant, qos, NULL), "dds_create_subscriber");
  dds_delete_qos(qos);

  /* The learner's StreamQos (common/transport/qos.cpp): reliable, volatile, keep-last 64.
   * Reliability must be requested: Cyclone's reader default is best-effort, which matches a
   * reliable writer but may lose samples. Keep-last 64 is what the learner's own readers keep,
   * room for a burst of updates while this process writes. */
  qos = dds_create_qos();
  if (qos == NULL) Fail("dds_create_qos: out of memory");
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 64);
  const dds_entity_t reader = Check(dds_create_reader(subscriber, topic, qos, NULL), "dds_create_reader(qs/metrics)");
  dds_delete_qos(qos);

  /* Block on a waitset until data arrives (not a polling loop on dds_take). */
  const dds_entity_t waitset = Check(dds_create_waitset(participant), "dds_create_waitset");
  const dds_entity_t readable = Check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition");
  Check(dds_waitset_attach(waitset, readable, reader), "dds_waitset_attach");

  const dds_time_t deadline = timeout_s > 0.0 ? dds_time() + (dds_duration_t)(timeout_s * 1e9) : DDS_NEVER;
  unsigned long seen = 0;
  while (!g_stop && (count == 0 || seen < count)) {
    const dds_time_t now = dds_time();
    if (now >= deadline) {
      Fail("%lu of %lu samples on qs/metrics of run '%s' (domain %lu) within %g s: is the run up, and is "
           "CYCLONEDDS_URI the run's profile (see --help)?",
           seen, count, run, domain, timeout_s);
    }
    dds_time_t wake = now + DDS_MSECS(500);
    if (wake > deadline) wake = deadline;
    Check(dds_waitset_wait_until(waitset, NULL, 0, wake), "dds_waitset_wait_until");

    void *samples[TAKE_BATCH] = {NULL}; /* NULL pointers: Cyclone loans its own buffers */
    dds_sample_info_t infos[TAKE_BATCH];
    const dds_return_t n = Check(dds_take(reader, samples, infos, TAKE_BATCH, TAKE_BATCH), "dds_take(qs/metrics)");
    for (dds_return_t k = 0; k < n && (count == 0 || seen < count); ++k) {
      /* Invalid samples only say that a writer went away (instance state), no data. */
      if (!infos[k].valid_data) continue;
      WriteFrame(&((const qs_Envelope *)samples[k])->payload);
      ++seen;
    }
    if (n > 0) Check(dds_return_loan(reader, samples, n), "dds_return_loan");
  }
  /* Deleting the participant deletes the topic, subscriber, reader and waitset with it. */
  Check(dds_delete(participant), "dds_delete(participant)");
  if (count > 0 && seen < count) Fail("interrupted after %lu of %lu samples", seen, count);
  return 0;
}
