// The live view's core (label "core"): the foxglove.websocket.v1 messages byte for byte and as
// JSON, client message parsing with its errors, the drop-oldest queue's bound and order, the
// log-time decimator, the scene builder's frame conversion (NWU -> ENU) and contents, and the
// client tracks of --allow-publish (which topics, the strict reader, the controller's check).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "tandem/view/client_queue.hpp"
#include "tandem/view/client_tracks.hpp"
#include "tandem/view/protocol.hpp"
#include "tandem/view/scene.hpp"

using namespace tandem::view;
using nlohmann::json;

TEST(ViewProtocol, MessageDataLayout) {
  const uint8_t payload[] = {0, 1, 0, 0, 42};
  const std::string f = message_data(0x01020304u, 0x1122334455667788ull, payload, sizeof payload);
  ASSERT_EQ(f.size(), 1 + 4 + 8 + sizeof payload);
  const auto* p = reinterpret_cast<const uint8_t*>(f.data());
  EXPECT_EQ(p[0], 0x01);
  EXPECT_EQ(p[1], 0x04);  // little-endian subscription id
  EXPECT_EQ(p[4], 0x01);
  EXPECT_EQ(read_u32_le(p + 1), 0x01020304u);
  EXPECT_EQ(p[5], 0x88);  // little-endian timestamp
  EXPECT_EQ(read_u64_le(p + 5), 0x1122334455667788ull);
  EXPECT_EQ(std::string(f.data() + 13, sizeof payload), std::string(reinterpret_cast<const char*>(payload), sizeof payload));
  const std::string t = time_message(1'500'000'000ull);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(static_cast<uint8_t>(t[0]), 0x02);
  EXPECT_EQ(read_u64_le(reinterpret_cast<const uint8_t*>(t.data()) + 1), 1'500'000'000ull);
}

TEST(ViewProtocol, ServerJson) {
  const json ad = json::parse(advertise_json({{3, "tandem/vehicle_state", "cdr", "tandem::msg::VehicleState", "module x {};", "omgidl"}}));
  EXPECT_EQ(ad["op"], "advertise");
  EXPECT_EQ(ad["channels"][0]["id"], 3);
  EXPECT_EQ(ad["channels"][0]["topic"], "tandem/vehicle_state");
  EXPECT_EQ(ad["channels"][0]["schemaEncoding"], "omgidl");
  EXPECT_EQ(ad["channels"][0]["schema"], "module x {};");
  const json un = json::parse(unadvertise_json({3, 4}));
  EXPECT_EQ(un["channelIds"], json::array({3, 4}));
  const json st = json::parse(status_json(StatusLevel::Warning, "dropped 2 messages", "drops"));
  EXPECT_EQ(st["op"], "status");
  EXPECT_EQ(st["level"], 1);
  EXPECT_EQ(st["id"], "drops");
  EXPECT_FALSE(json::parse(status_json(StatusLevel::Error, "x")).contains("id"));
  ServerInfo info{"tandem view", {"time"}, {}, {{"source", "file"}}, "s1"};
  const json si = json::parse(server_info_json(info));
  EXPECT_EQ(si["op"], "serverInfo");
  EXPECT_EQ(si["capabilities"], json::array({"time"}));
  EXPECT_EQ(si["sessionId"], "s1");
}

TEST(ViewProtocol, ClientMessages) {
  ClientOp s = parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":5},{"id":1,"channelId":6}]})");
  EXPECT_EQ(s.kind, ClientOp::Kind::Subscribe);
  ASSERT_EQ(s.subscribe.size(), 2u);
  EXPECT_EQ(s.subscribe[1], (std::pair<uint32_t, uint32_t>{1, 6}));
  ClientOp u = parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0]})");
  EXPECT_EQ(u.kind, ClientOp::Kind::Unsubscribe);
  EXPECT_EQ(u.ids, std::vector<uint32_t>{0});
  ClientOp a = parse_client_text(R"({"op":"advertise","channels":[{"id":1,"topic":"tandem/obstacle_track","encoding":"json","schemaName":"t"}]})");
  EXPECT_EQ(a.kind, ClientOp::Kind::Advertise);
  EXPECT_EQ(a.advertise.at(0).topic, "tandem/obstacle_track");
  EXPECT_EQ(parse_client_text(R"({"op":"getParameters","parameterNames":[]})").kind, ClientOp::Kind::Other);
  auto error_of = [](const std::string& text) {
    try {
      parse_client_text(text);
    } catch (const ProtocolError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":-1}]})"),
            "subscriptions[0].channelId: not an unsigned 32-bit integer");
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":[{"id":0}]})"), "subscriptions[0].channelId: missing");
  EXPECT_EQ(error_of(R"({"op":"unsubscribe"})"), "subscriptionIds: missing or not an array");
  EXPECT_NE(error_of("{nope").find("not JSON"), std::string::npos);
  EXPECT_EQ(error_of("[1]"), "not a JSON object");
  const uint8_t bin[] = {1, 7, 0, 0, 0, 'h', 'i'};
  const ClientMessage m = parse_client_binary(bin, sizeof bin);
  EXPECT_EQ(m.channel_id, 7u);
  EXPECT_EQ(m.payload, "hi");
  const uint8_t bad_op[] = {2, 7, 0, 0, 0};
  EXPECT_THROW(parse_client_binary(bad_op, sizeof bad_op), ProtocolError);
  EXPECT_THROW(parse_client_binary(bin, 4), ProtocolError);
}

TEST(ViewQueue, DropsOldestDataWithinTheBound) {
  ClientQueue q(100);
  q.push({"info", false, false});
  for (int i = 0; i < 10; ++i) q.push({std::string(30, static_cast<char>('a' + i)), true, true});
  // 3 data frames of 30 bytes fit in 100: the newest three are kept, 7 dropped
  EXPECT_EQ(q.dropped_total(), 7u);
  EXPECT_LE(q.data_bytes(), 100u);
  EXPECT_EQ(q.take_new_drops(), 7u);
  EXPECT_EQ(q.take_new_drops(), 0u);
  q.push({"status", false, false});  // control frames are never dropped and go first
  EXPECT_EQ(q.pop()->bytes, "info");
  EXPECT_EQ(q.pop()->bytes, "status");
  EXPECT_EQ(q.pop()->bytes[0], 'h');
  EXPECT_EQ(q.pop()->bytes[0], 'i');
  EXPECT_EQ(q.pop()->bytes[0], 'j');
  EXPECT_FALSE(q.pop());
  EXPECT_TRUE(q.empty());
  q.push({std::string(101, 'x'), true, true});  // larger than the bound: itself dropped
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.dropped_total(), 8u);
}

TEST(ViewDecimator, KeepsTheFirstOfEachBucketPerStream) {
  Decimator d(60.0);
  int kept = 0;
  for (uint64_t step = 0; step < 1000; ++step) kept += d.keep(1, step * 1'000'000u);
  EXPECT_EQ(kept, 60);  // one second of a 1 kHz stream
  EXPECT_TRUE(d.keep(2, 5'000'000u));   // another stream has its own buckets
  EXPECT_TRUE(d.keep(1, 0));            // time going back (a file played again) starts anew
  EXPECT_FALSE(d.keep(1, 1'000'000u));
  Decimator all(0.0);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(all.keep(1, 0));
}

TEST(ViewScene, EnuFromNwu) {
  // north (NWU +x) is ENU +y; west (NWU +y) is ENU -x
  EXPECT_EQ(enu_from_nwu({1, 0, 0}), (std::array<double, 3>{0, 1, 0}));
  EXPECT_EQ(enu_from_nwu({0, 1, 2}), (std::array<double, 3>{-1, 0, 2}));
  // a vehicle heading north (identity attitude in NWU) heads +y in ENU: its body x maps to (0, 1, 0)
  const auto q = enu_quat_from_nwu({1, 0, 0, 0});
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double bx[3] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};  // R * (1,0,0)
  EXPECT_NEAR(bx[0], 0, 1e-12);
  EXPECT_NEAR(bx[1], 1, 1e-12);
  EXPECT_NEAR(bx[2], 0, 1e-12);
  // heading west (yaw +90 deg in NWU) is ENU -x
  const double c = std::sqrt(0.5);
  const auto q2 = enu_quat_from_nwu({c, 0, 0, c});
  const double yaw = std::atan2(2 * (q2[0] * q2[3] + q2[1] * q2[2]), 1 - 2 * (q2[2] * q2[2] + q2[3] * q2[3]));
  EXPECT_NEAR(std::abs(yaw), M_PI, 1e-12);
}

TEST(ViewScene, UpdateHoldsTheRun) {
  SceneBuilder s;
  s.set_config(json::parse(R"({"controller":{"task1_obstacles":{"a_x":2,"a_y":2,"a_z":8,"n":2,"varsigma":0.001}},
    "obstacles":[{"buildings":[{"min_world_m":[0,0,0],"max_world_m":[10,20,5],"spacing_m":2.5}]}]})"));
  tandem::msg::VehicleState v{};
  v.vehicle_id = 1;
  v.header.step = 40;
  v.p_world_m = {3, 4, 5};
  v.q_world_body = {1, 0, 0, 0};
  s.on_vehicle(v);
  tandem::msg::PayloadState p{};
  p.p_world_m = {1, 2, 0.5};
  s.on_payload(p);
  tandem::msg::CableShape cs{};
  cs.cable_count = 2;
  cs.nodes_per_cable = 2;
  cs.p_world_m = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {1, 0, 1}};
  s.on_cable(cs);
  tandem::msg::ObstacleTrackSet ts{};
  tandem::msg::ObstacleTrack tr{};
  tr.p_world_m = {6, 12, 4};
  ts.tracks.push_back(tr);
  s.on_tracks(ts);
  tandem::msg::WindField wf{};
  tandem::msg::WindWindow ww{};
  ww.t_start_ns = 0;
  ww.t_end_ns = 1'000'000'000;
  ww.v_world_m_s = {5, 0, 0};
  wf.windows.push_back(ww);
  s.on_wind(wf);
  const json moving = json::parse(s.update_json(50'000'000, false));
  std::map<std::string, json> e;
  for (const auto& x : moving["entities"]) e[x["id"]] = x;
  ASSERT_TRUE(e.count("vehicle_1") && e.count("payload") && e.count("cables") && e.count("wind"));
  EXPECT_FALSE(e.count("obstacles"));
  EXPECT_EQ(e["vehicle_1"]["frame_id"], "world");
  EXPECT_EQ(e["vehicle_1"]["timestamp"]["nsec"], 40'000'000);  // the vehicle frame's own time
  EXPECT_EQ(e["vehicle_1"]["cubes"][0]["pose"]["position"], json({{"x", -4.0}, {"y", 3.0}, {"z", 5.0}}));
  EXPECT_EQ(e["cables"]["lines"].size(), 2u);
  EXPECT_EQ(e["cables"]["lines"][1]["points"][0], json({{"x", -0.0}, {"y", 1.0}, {"z", 0.0}}));
  EXPECT_EQ(e["wind"]["arrows"].size(), 1u);  // the window is active at 50 ms
  const auto ax = s.activation_semi_axes_m(0);
  EXPECT_NEAR(ax[0], std::sqrt(2 * -std::log(0.001)), 1e-12);
  EXPECT_NEAR(ax[2], std::sqrt(8 * -std::log(0.001)), 1e-12);
  const json all = json::parse(s.update_json(2'000'000'000, true));
  std::map<std::string, json> f;
  for (const auto& x : all["entities"]) f[x["id"]] = x;
  ASSERT_TRUE(f.count("obstacles") && f.count("buildings"));
  EXPECT_EQ(f["wind"]["arrows"].size(), 0u);  // no window at 2 s
  EXPECT_EQ(f["obstacles"]["spheres"][0]["size"]["z"], 2 * ax[2]);
  EXPECT_EQ(f["buildings"]["cubes"][0]["size"], json({{"x", 20.0}, {"y", 10.0}, {"z", 5.0}}));
  EXPECT_EQ(f["buildings"]["cubes"][0]["pose"]["position"], json({{"x", -10.0}, {"y", 5.0}, {"z", 2.5}}));
  const json schema = json::parse(SceneBuilder::json_schema());
  EXPECT_EQ(schema["title"], "foxglove.SceneUpdate");
}

TEST(ViewScene, LiveStatusFromTelemetry) {
  LiveStatus live;
  tandem::msg::RunConfig rc{};
  tandem::msg::RosterEntry e{};
  e.component_id = 3;
  e.name = "cable";
  rc.roster.push_back(e);
  live.on_run_config(rc);
  tandem::msg::Progress pr{};
  pr.component_id = 3;
  pr.last_completed_step = 120;
  live.on_progress(pr);
  tandem::msg::FormationTelemetry t{};
  t.e_xy_m = {3, 4};
  t.f_filtered_n = {30, 10};
  t.d_m = 7.5;
  t.flags = 1u << 31;
  live.on_telemetry(t);
  tandem::msg::Reference r{};
  r.rho = 0.6;
  live.on_reference(r);
  const json j = json::parse(live.json_text(2'500'000'000));
  EXPECT_DOUBLE_EQ(j["t_s"], 2.5);
  EXPECT_DOUBLE_EQ(j["e_xy_m"], 5.0);
  EXPECT_DOUBLE_EQ(j["load_share"], 0.75);
  EXPECT_DOUBLE_EQ(j["rho"], 0.6);
  EXPECT_EQ(j["inputs_missing"], 1);
  EXPECT_EQ(j["members"][0], json({{"name", "cable"}, {"step", 120}}));
  EXPECT_EQ(json::parse(LiveStatus::json_schema())["title"], "tandem.LiveStatus");
}

TEST(ViewClientTracks, OnlyObstacleTracksInJsonAndOnlyWhenAllowed) {
  const ClientChannel track{1, "tandem/obstacle_track", "json", "tandem::msg::ObstacleTrack"};
  EXPECT_EQ(client_channel_refusal(track, true), "");
  EXPECT_NE(client_channel_refusal(track, false).find("--allow-publish"), std::string::npos);
  EXPECT_NE(client_channel_refusal({2, "tandem/obstacle_track", "cdr", ""}, true).find("JSON"), std::string::npos);
  for (const bool allow : {false, true}) {
    EXPECT_NE(client_channel_refusal({3, "tandem/velocity_command", "json", ""}, allow).find("never commands"), std::string::npos);
    EXPECT_NE(client_channel_refusal({4, "tandem/obstacle_tracks", "json", ""}, allow), "");
  }
}

TEST(ViewClientTracks, ParsedStampedOnArrivalAndChecked) {
  const int64_t now = 1'700'000'000'000'000'000;
  const ClientTrackResult ok = client_track(
      R"({"source_id": 7, "track_id": 2, "p_world_m": [6, 12, 4], "v_world_m_s": [0, -1, 0], "valid_s": 0.5})", "m1", 3, now);
  ASSERT_TRUE(ok.track) << ok.error;
  EXPECT_EQ(ok.track->source_id, 7u);
  EXPECT_EQ(ok.track->track_id, 2u);
  EXPECT_EQ(ok.track->p_world_m.y, 12.0);
  EXPECT_EQ(ok.track->v_world_m_s.y, -1.0);
  EXPECT_EQ(ok.track->stamp_ns, now);
  EXPECT_EQ(ok.track->valid_until_ns, now + 500'000'000);
  EXPECT_EQ(ok.track->source, "view-client-3");
  // stamp_s relative to t_s, the client's time of sending
  const ClientTrackResult earlier = client_track(R"({"source_id": 7, "track_id": 1, "p_world_m": [0, 0, 0], "t_s": 10, "stamp_s": 9.75})", "m", 1, now);
  ASSERT_TRUE(earlier.track) << earlier.error;
  EXPECT_EQ(earlier.track->stamp_ns, now - 250'000'000);

  ClientTrackCounts counts;
  counts.count(ok);
  const std::pair<const char*, const char*> bad[] = {
      {"not json", "invalid JSON"},
      {R"({"source_id": 7, "track_id": 1, "p_world_m": [1, 2]})", "p_world_m"},
      {R"({"source_id": 7, "track_id": 1, "p_world_m": [1, 2, 3], "colour": "red"})", "colour"},
      {R"({"source_id": -1, "track_id": 1, "p_world_m": [1, 2, 3]})", "source_id"},
      {R"({"track_id": 1, "p_world_m": [1, 2, 3]})", "source_id"},
  };
  for (const auto& [text, field] : bad) {
    const ClientTrackResult r = client_track(text, "client 1 message 9", 1, now);
    EXPECT_FALSE(r.track) << text;
    EXPECT_EQ(r.cause, ClientTrackCause::BadMessage) << text;
    EXPECT_NE(r.error.find("client 1 message 9"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find(field), std::string::npos) << r.error;
    counts.count(r);
  }
  const ClientTrackResult future = client_track(R"({"source_id": 7, "track_id": 1, "p_world_m": [0, 0, 0], "stamp_s": 5})", "m", 1, now);
  EXPECT_FALSE(future.track);
  EXPECT_EQ(future.cause, ClientTrackCause::FutureStamp);
  counts.count(future);
  const ClientTrackResult stale = client_track(R"({"source_id": 7, "track_id": 1, "p_world_m": [0, 0, 0], "t_s": 5, "stamp_s": 1, "valid_s": 1})", "m", 1, now);
  EXPECT_FALSE(stale.track);
  EXPECT_EQ(stale.cause, ClientTrackCause::Stale);
  counts.count(stale);
  EXPECT_EQ(counts.text(), "1 written, 7 refused (bad_message 5, future_stamp 1, stale 1)");
}
