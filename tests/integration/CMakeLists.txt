# Multi-process integration tests: real tandem processes on loopback, both vendors.
set(it_env "TANDEM=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR}")
set(it_dir ${CMAKE_CURRENT_SOURCE_DIR})

function(tandem_add_it name)
  cmake_parse_arguments(I "" "TIMEOUT" "COMMAND;LABELS;ENV;FIXTURES_SETUP;FIXTURES_REQUIRED" ${ARGN})
  add_test(NAME ${name} COMMAND ${I_COMMAND})
  # RUN_SERIAL: each of these starts up to 9 processes; on 2 cores they must not compete with
  # each other (the abort test measures a deadline).
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${it_env};${I_ENV}" TIMEOUT ${I_TIMEOUT} LABELS "integration;${I_LABELS}"
                                          RUN_SERIAL TRUE)
  if(I_FIXTURES_SETUP)
    set_tests_properties(${name} PROPERTIES FIXTURES_SETUP ${I_FIXTURES_SETUP})
  endif()
  if(I_FIXTURES_REQUIRED)
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${I_FIXTURES_REQUIRED})
  endif()
endfunction()

# Digest equality over the first seconds of figure-eight.json: every component, every step, in
# every placement and vendor, against the in-process run on the local transport: 5 s (take-off)
# and 20 s (the payload lifts off at about 8 s) in every placement. A lock-step member on the
# same machine is lost only when its process has ended or is stopped, so load alone never
# aborts these runs (docs/performance.md). A fifth field would label a placement's 20 s variant
# (e.g. soak).
set(placements "")
if(TANDEM_WITH_FASTDDS)
  list(APPEND placements "single_fastdds:run:single-process.json:fastdds:"
                         "per_component_fastdds:launch:per-component.json:fastdds:")
endif()
if(TANDEM_WITH_CYCLONEDDS)
  list(APPEND placements "single_cyclonedds:run:single-process.json:cyclonedds:"
                         "per_component_cyclonedds:launch:per-component.json:cyclonedds:"
                         "physics_process_cyclonedds:launch:physics-process.json:cyclonedds:")
endif()
if(TANDEM_WITH_FASTDDS AND TANDEM_WITH_CYCLONEDDS)
  list(APPEND placements "mixed_vendor:launch:mixed-vendor.json:cyclonedds:")
endif()
foreach(seconds 5 20)
  set(dur_env "DURATION=${seconds}")
  tandem_add_it(digest${seconds}s.reference_local TIMEOUT 300 ENV ${dur_env}
                COMMAND ${it_dir}/digest_run.sh reference run single-process.json local FIXTURES_SETUP digest_ref_${seconds})
  foreach(p IN LISTS placements)
    string(REPLACE ":" ";" parts "${p}")
    list(GET parts 0 pname)
    list(GET parts 1 how)
    list(GET parts 2 deploy)
    list(GET parts 3 dds)
    list(LENGTH parts n)
    set(label "")
    if(seconds EQUAL 20 AND n GREATER 4)
      list(GET parts 4 label)
    endif()
    tandem_add_it(digest${seconds}s.${pname} TIMEOUT 900 LABELS "${label}" ENV ${dur_env}
                  COMMAND ${it_dir}/digest_run.sh ${pname} ${how} ${deploy} ${dds} FIXTURES_REQUIRED digest_ref_${seconds})
  endforeach()
endforeach()

# Gauss-Seidel coupling (the cable waits for the vehicles' step): the same digests in-process
# and one process per component, with the helicopters on Fast DDS and the rest on Cyclone.
tandem_add_it(digest5s.gauss_seidel_reference_local TIMEOUT 300 ENV DURATION=5 COUPLING=gauss_seidel
              COMMAND ${it_dir}/digest_run.sh reference run single-process.json local FIXTURES_SETUP digest_ref_gs)
if(TANDEM_WITH_FASTDDS AND TANDEM_WITH_CYCLONEDDS)
  tandem_add_it(digest5s.gauss_seidel_mixed_vendor TIMEOUT 900 ENV DURATION=5 COUPLING=gauss_seidel
                COMMAND ${it_dir}/digest_run.sh mixed_vendor launch mixed-vendor.json cyclonedds FIXTURES_REQUIRED digest_ref_gs)
endif()

# Abort on kill -9 of one member, on each vendor; and the launcher's supervision.
if(TANDEM_WITH_CYCLONEDDS)
  tandem_add_it(abort.kill_member_cyclonedds TIMEOUT 120 COMMAND ${it_dir}/kill_member.sh cyclonedds)
  tandem_add_it(abort.launcher_cyclonedds TIMEOUT 120 COMMAND ${it_dir}/launch_abort.sh cyclonedds)
  # Cyclone's iceoryx shared memory: its start-up losses in Debian's 0.10.2 against the vendor
  # file's default, and the RouDi that tandem launch runs for it (started, supervised, cleaned up).
  tandem_add_it(iceoryx.roudi_lifecycle TIMEOUT 180 LABELS transport COMMAND ${it_dir}/cyclone_iceoryx.sh roudi)
  if(TARGET cyclonedds_probe)
    tandem_add_it(iceoryx.startup_loss TIMEOUT 120 LABELS transport ENV PROBE=$<TARGET_FILE:cyclonedds_probe>
                  COMMAND ${it_dir}/cyclone_iceoryx.sh startup)
    tandem_add_it(iceoryx.carries_samples TIMEOUT 120 LABELS transport ENV PROBE=$<TARGET_FILE:cyclonedds_probe>
                  COMMAND ${it_dir}/cyclone_iceoryx.sh carries)
    set_tests_properties(iceoryx.carries_samples PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  set_tests_properties(iceoryx.roudi_lifecycle PROPERTIES SKIP_RETURN_CODE 77)
  if(TEST iceoryx.startup_loss)
    set_tests_properties(iceoryx.startup_loss PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endif()
if(TANDEM_WITH_FASTDDS)
  tandem_add_it(abort.kill_member_fastdds TIMEOUT 120 COMMAND ${it_dir}/kill_member.sh fastdds)
  # The same on Fast DDS, whose resource-limit rules differ: the reader that counts the ignored
  # tracks must ask for no more than Fast DDS accepts.
  tandem_add_it(tracks.live_ignored_lockstep_fastdds TIMEOUT 180 COMMAND ${it_dir}/live_tracks_lockstep.sh fastdds)
endif()

# Asynchronous runs that fail safe: one process per component starts calmly.
if(TANDEM_WITH_CYCLONEDDS)
  tandem_add_it(async.startup_per_component_cyclonedds TIMEOUT 120 COMMAND ${it_dir}/async_startup.sh cyclonedds)
  # Failsafes: stale commands -> hover and resume; stale vehicle and payload states -> the
  # controller stops commanding and says so; a restarted controller rejoins and the run goes on.
  # The physics (both helicopters and the cable) in one process, as an async deployment should
  # keep it (deploy/physics-process.json, docs/async-and-external-tracks.md).
  tandem_add_it(async.failsafe_physics_process_cyclonedds TIMEOUT 180
                COMMAND ${it_dir}/async_failsafe.sh cyclonedds physics)
  # Both run under SCHED_RR (raise_priority, tests/integration/lib.sh): an async run is a
  # real-time program, and on a shared machine nice does not help (autogroups).
  # The same with the helicopters and the cable in two processes: the stiff hook spring then
  # couples two processes across DDS at 1 kHz in real time, which only holds while both keep
  # real time, so the result depends on the scheduler and the load (soak; figures in
  # docs/async-and-external-tracks.md). An async deployment should not split them
  # (deploy/README.md); the run's warning says so.
  tandem_add_it(async.failsafe_split_physics_cyclonedds TIMEOUT 180 LABELS soak
                COMMAND ${it_dir}/async_failsafe.sh cyclonedds split)
  # Malformed tracks played by a roster member change no digest and are counted by cause.
  tandem_add_it(tracks.flood_lockstep_cyclonedds TIMEOUT 180 COMMAND ${it_dir}/track_flood.sh cyclonedds)
  # Live tracks are async-only: a lock-step run ignores live single updates (its digests equal
  # the clean run's) and says so.
  tandem_add_it(tracks.live_ignored_lockstep_cyclonedds TIMEOUT 180 COMMAND ${it_dir}/live_tracks_lockstep.sh cyclonedds)
endif()

# An outside application injects an obstacle into an async run on the other vendor:
# the plain-C Cyclone client (tests/external, linked to libddsc only) into a Fast DDS run,
# tandem inject on Fast DDS into a Cyclone run, and the C++ Fast DDS client (tests/external,
# linked to libfastrtps/libfastcdr only) into a Cyclone run.
if(TANDEM_WITH_CYCLONEDDS AND TANDEM_WITH_FASTDDS)
  tandem_add_it(external.c_client_cyclonedds_into_fastdds_run TIMEOUT 180
                COMMAND ${it_dir}/external_client.sh fastdds $<TARGET_FILE:cyclone_obstacle_client>)
  tandem_add_it(external.inject_fastdds_into_cyclonedds_run TIMEOUT 180
                COMMAND ${it_dir}/external_client.sh cyclonedds inject-fastdds)
  # The independent Fast DDS client (fastddsgen + libfastrtps/libfastcdr only) into a Cyclone run.
  tandem_add_it(external.fastdds_client_into_cyclonedds_run TIMEOUT 180
                COMMAND ${it_dir}/external_client.sh cyclonedds $<TARGET_FILE:fastdds_obstacle_client>)
endif()

# Garbage from a raw DDS writer of tandem's type names into a lock-step run, on each vendor
# (robustness.md): rejected and counted per sample, the digests those of a clean run (2 s).
if(TANDEM_WITH_FASTDDS)
  tandem_add_it(robustness.garbage_writer_fastdds TIMEOUT 180 LABELS robustness
                COMMAND ${it_dir}/garbage_writer.sh fastdds $<TARGET_FILE:fastdds_garbage_writer> 2)
endif()
if(TANDEM_WITH_FASTDDS AND TANDEM_WITH_CYCLONEDDS)
  tandem_add_it(robustness.garbage_writer_cyclonedds TIMEOUT 180 LABELS robustness
                COMMAND ${it_dir}/garbage_writer.sh cyclonedds $<TARGET_FILE:fastdds_garbage_writer> 2)
endif()

# Smoke runs: the city for 20 s (500 wall points as obstacles), an asynchronous run of 10 s,
# and the kinematic vehicles in place of the helicopters.
tandem_add_it(smoke.city_20s TIMEOUT 300 COMMAND ${it_dir}/smoke.sh city.json 20 lockstep local)
# The whole city run (150 s simulated, about 30 s of wall time on a quiet machine): avoidance at
# both buildings, positive clearance of every body, arrival on time.
tandem_add_it(fidelity.city_avoidance_helicopters TIMEOUT 900 LABELS fidelity COMMAND ${it_dir}/city_avoidance.sh)
tandem_add_it(fidelity.city_avoidance_kinematic TIMEOUT 900 LABELS fidelity
              COMMAND ${it_dir}/city_avoidance.sh kinematic-single-process.json)
if(TANDEM_WITH_CYCLONEDDS)
  tandem_add_it(smoke.async_10s_cyclonedds TIMEOUT 120 COMMAND ${it_dir}/smoke.sh figure-eight.json 10 async cyclonedds)
endif()
tandem_add_it(smoke.kinematic_vehicles_20s TIMEOUT 300
              COMMAND ${it_dir}/smoke.sh figure-eight.json 20 lockstep local kinematic-single-process.json)

# The full 240 s figure-eight in one process on the local transport: 27-38 s of wall time at
# load 25-30 on 2 cores (tests/stress/soak.sh), so in the default set.
tandem_add_it(smoke.figure_eight_240s TIMEOUT 600 COMMAND ${it_dir}/smoke.sh figure-eight.json 240 lockstep local)

# Three hosts: deploy/three-hosts.json on three network-namespace hosts that the test makes and
# removes (tests/integration/netns_hosts.sh), discovery by unicast peers only, one
# `tandem launch --host` per host. 5 s in the default set, 20 s under soak. Skipped (exit 77,
# with the reason) only where namespaces cannot be made.
function(tandem_add_hosts_it name seconds label)
  tandem_add_it(${name} TIMEOUT 600 LABELS "hosts;${label}" ENV DURATION=${seconds}
                COMMAND ${it_dir}/three_hosts.sh ${ARGN} FIXTURES_REQUIRED digest_ref_${seconds})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()
tandem_add_it(hosts.cli_errors TIMEOUT 60 LABELS hosts COMMAND ${it_dir}/three_hosts.sh cli)
tandem_add_it(hosts.netns_harness_cleanup TIMEOUT 120 LABELS hosts COMMAND ${it_dir}/netns_hosts_selftest.sh)
set_tests_properties(hosts.netns_harness_cleanup PROPERTIES SKIP_RETURN_CODE 77)
foreach(seconds 5 20)
  set(label "")
  if(seconds EQUAL 20)
    set(label soak)
  endif()
  if(TANDEM_WITH_CYCLONEDDS)
    tandem_add_hosts_it(hosts${seconds}s.digest_cyclonedds ${seconds} "${label}" digest cyclonedds cyclonedds cyclonedds)
    tandem_add_hosts_it(hosts${seconds}s.loss10_cyclonedds ${seconds} "${label}" loss cyclonedds 10)
    tandem_add_hosts_it(hosts${seconds}s.async_cyclonedds ${seconds} "${label}" async cyclonedds)
  endif()
  if(TANDEM_WITH_FASTDDS)
    tandem_add_hosts_it(hosts${seconds}s.digest_fastdds ${seconds} "${label}" digest fastdds fastdds fastdds)
  endif()
  if(TANDEM_WITH_FASTDDS AND TANDEM_WITH_CYCLONEDDS)
    tandem_add_hosts_it(hosts${seconds}s.digest_mixed ${seconds} "${label}" digest fastdds cyclonedds cyclonedds)
  endif()
endforeach()
# The async run on Fast DDS: the async start waits until every member has heard every member,
# so no process joins the run under way and the monitor gets its 60 Hz samples from the start;
# the 5 s variant is in the default set, the 20 s ones stay under soak like the others.
if(TANDEM_WITH_FASTDDS)
  tandem_add_hosts_it(hosts20s.loss10_fastdds 20 soak loss fastdds 10)
  tandem_add_hosts_it(hosts5s.async_fastdds 5 "" async fastdds)
  tandem_add_hosts_it(hosts20s.async_fastdds 20 soak async fastdds)
endif()
# tandem campaign (tests/campaign): the local engine (table, knee, resume, a point alone bit for
# bit, Monte Carlo, bad paths, timeouts); the Slurm engine against a single-node cluster the
# test starts, equal to the local engine; the full wind sweep against docs/wind-sweep.md (soak).
set(campaign_dir ${PROJECT_SOURCE_DIR}/tests/campaign)
tandem_add_it(campaign.local_engine COMMAND ${campaign_dir}/local_engine.sh TIMEOUT 400 LABELS "campaign")
tandem_add_it(campaign.slurm_cluster COMMAND ${campaign_dir}/slurm_cluster.sh TIMEOUT 400 LABELS "campaign")
tandem_add_it(soak.campaign_wind_sweep COMMAND ${campaign_dir}/wind_sweep_doc.sh TIMEOUT 3600 LABELS "campaign;soak")
