/* An independent ROS 2 peer on Cyclone DDS: plain C, built in the tests only from the IDL that
 * ROS 2's own msg2idl makes of the generated tandem_msgs .msg files, renamed to the types
 * rmw announces on DDS (tandem_msgs::msg::dds_::X_; ros_idl_to_dds.py) and compiled with
 * Cyclone's idlc, linked to libddsc alone, nothing of tandem.
 *
 * usage: ros2_cyclone_peer DOMAIN SECONDS
 * Subscribes to rt/tandem/vehicle_1/state, rt/tandem/vehicle_2/state (VehicleState) and
 * rt/tandem/payload_state (PayloadState), reliable and volatile as ROS 2's default QoS but
 * keeping the last 1,000 (a lock-step run is faster than real time: a reader of depth 10 that
 * prints every sample falls behind), and prints one JSON line per sample: {"topic": ..., "cdr": "<payload hex, the
 * encapsulation header included, as received>", "msg": {every field}} (doubles %.17g, 64-bit
 * integers as strings). The values come from Cyclone's own deserialisation of the received
 * bytes (ddsi_serdata_to_sample into idlc's C struct). Stops after SECONDS, or 3 s after the
 * last sample once one arrived. The participant is pinned to loopback.
 * Exit 0 when done, 1 on a DDS error, 2 on bad arguments. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "dds/ddsi/ddsi_serdata.h"
#include "tandem_msgs_ros2.h"

static const char* kLoopbackConfig =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
    "<NetworkInterface address=\"127.0.0.1\" multicast=\"true\"/></Interfaces>"
    "<AllowMulticast>spdp</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";

static double mono_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void doubles(const char* name, const double* v, int n) {
  printf("\"%s\": [", name);
  for (int i = 0; i < n; ++i) printf("%s%.17g", i ? ", " : "", v[i]);
  printf("]");
}

static void header(const tandem_msgs_msg_dds__FrameHeader_* h) {
  printf("\"header\": {\"producer_id\": %" PRIu32 ", \"step\": \"%" PRIu64 "\", \"run_id\": \"%" PRIu64
         "\", \"stamp_ns\": \"%" PRId64 "\"}",
         h->producer_id, h->step, h->run_id, h->stamp_ns);
}

static void print_vehicle(const tandem_msgs_msg_dds__VehicleState_* m) {
  printf("{\"vehicle_id\": %" PRIu32 ", ", m->vehicle_id);
  header(&m->header);
  printf(", ");
  doubles("p_world_m", m->p_world_m, 3);
  printf(", ");
  doubles("v_world_m_s", m->v_world_m_s, 3);
  printf(", ");
  doubles("q_world_body", m->q_world_body, 4);
  printf(", ");
  doubles("omega_body_rad_s", m->omega_body_rad_s, 3);
  printf(", \"psi_rad\": %.17g, ", m->psi_rad);
  doubles("p_joint_world_m", m->p_joint_world_m, 3);
  printf(", ");
  doubles("v_joint_world_m_s", m->v_joint_world_m_s, 3);
  printf(", \"rotor_speed_rad_s\": %.17g, ", m->rotor_speed_rad_s);
  doubles("servo_cmd", m->servo_cmd, 5);
  printf("}");
}

static void print_payload(const tandem_msgs_msg_dds__PayloadState_* m) {
  printf("{");
  header(&m->header);
  printf(", ");
  doubles("p_world_m", m->p_world_m, 3);
  printf(", ");
  doubles("v_world_m_s", m->v_world_m_s, 3);
  printf(", \"on_ground\": %s}", m->on_ground ? "true" : "false");
}

int main(int argc, char** argv) {
  if (argc != 3 || atof(argv[2]) <= 0) {
    fprintf(stderr, "usage: %s DOMAIN SECONDS\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const double seconds = atof(argv[2]);
  const dds_entity_t dom = dds_create_domain(domain, kLoopbackConfig);
  if (dom < 0) return fprintf(stderr, "dds_create_domain: %s\n", dds_strretcode(dom)), 1;
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) return fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(participant)), 1;
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1000);
  const char* names[3] = {"rt/tandem/vehicle_1/state", "rt/tandem/vehicle_2/state", "rt/tandem/payload_state"};
  dds_entity_t readers[3];
  for (int i = 0; i < 3; ++i) {
    const dds_topic_descriptor_t* desc = i < 2 ? &tandem_msgs_msg_dds__VehicleState__desc : &tandem_msgs_msg_dds__PayloadState__desc;
    const dds_entity_t t = dds_create_topic(participant, desc, names[i], NULL, NULL);
    if (t < 0) return fprintf(stderr, "dds_create_topic %s: %s\n", names[i], dds_strretcode(t)), 1;
    readers[i] = dds_create_reader(participant, t, qos, NULL);
    if (readers[i] < 0) return fprintf(stderr, "dds_create_reader %s: %s\n", names[i], dds_strretcode(readers[i])), 1;
  }
  dds_delete_qos(qos);
  fprintf(stderr, "ros2_cyclone_peer: types %s, %s\n", tandem_msgs_msg_dds__VehicleState__desc.m_typename,
          tandem_msgs_msg_dds__PayloadState__desc.m_typename);
  const double start = mono_s();
  double last = start;
  long n = 0;
  unsigned char buf[4096];
  while (mono_s() - start < seconds) {
    if (n > 0 && mono_s() - last > 3.0) break;
    int any = 0;
    for (int i = 0; i < 3; ++i) {
      struct ddsi_serdata* sd[16];
      dds_sample_info_t info[16];
      const int32_t got = dds_takecdr(readers[i], sd, 16, info, DDS_ANY_STATE);
      if (got < 0) return fprintf(stderr, "dds_takecdr: %s\n", dds_strretcode(got)), 1;
      for (int32_t k = 0; k < got; ++k) {
        if (info[k].valid_data) {
          const uint32_t size = ddsi_serdata_size(sd[k]);
          if (size > sizeof buf) return fprintf(stderr, "payload of %u bytes\n", size), 1;
          ddsi_serdata_to_ser(sd[k], 0, size, buf);
          printf("{\"topic\": \"%s\", \"cdr\": \"", names[i]);
          for (uint32_t b = 0; b < size; ++b) printf("%02x", buf[b]);
          printf("\", \"msg\": ");
          if (i < 2) {
            tandem_msgs_msg_dds__VehicleState_ m;
            memset(&m, 0, sizeof m);
            if (!ddsi_serdata_to_sample(sd[k], &m, NULL, NULL)) return fprintf(stderr, "to_sample failed\n"), 1;
            print_vehicle(&m);
          } else {
            tandem_msgs_msg_dds__PayloadState_ m;
            memset(&m, 0, sizeof m);
            if (!ddsi_serdata_to_sample(sd[k], &m, NULL, NULL)) return fprintf(stderr, "to_sample failed\n"), 1;
            print_payload(&m);
          }
          printf("}\n");
          ++n;
          any = 1;
        }
        ddsi_serdata_unref(sd[k]);
      }
    }
    if (any) {
      last = mono_s();
    } else {
      dds_sleepfor(DDS_MSECS(2));
    }
  }
  fflush(stdout);
  fprintf(stderr, "ros2_cyclone_peer: %ld samples\n", n);
  dds_delete(participant);
  dds_delete(dom);
  return 0;
}
