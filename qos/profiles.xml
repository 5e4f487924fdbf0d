<?xml version="1.0" encoding="UTF-8"?>
<!--
  tandem's vendor-neutral QoS profiles: a strict subset of the OMG DDS-XML qos_library format
  (grammar and refusals: components/runtime/include/tandem/transport/qos_loader.hpp).
  The run mode selects the library; idl/topics.json names each topic's profile per mode.

  One <topic_qos> per profile: writers and readers of a topic use the same QoS. The loader
  refuses anything it cannot map onto both Fast DDS 2.9 and Cyclone DDS 0.10, and every profile
  that a topic uses states reliability, history, durability, deadline, lifespan, liveliness,
  resource limits and representation explicitly (the vendors' writer/reader defaults differ).

  durability_service is written out wherever durability is TRANSIENT_LOCAL: Cyclone 0.10 serves
  late joiners from durability_service.history, not from history (dds-runtime.md B.1.4), so it
  must mirror history; the loader checks that it does.

  latency_budget is 0 everywhere: a non-zero budget moves Cyclone onto its asynchronous write
  path (dds-runtime.md B.1.4 "Vendor knobs").

  Resource limits: Fast DDS 2.9 refuses max_samples < max_instances * max_samples_per_instance
  and defaults to 5000/10/400, so all three are set, with max_samples = their product.
-->
<dds xmlns="http://www.omg.org/dds/" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">

  <!-- ===================================================================================== -->
  <!-- Lock-step runs (dds-runtime.md B.1.4): every frame must arrive, in order, exactly once -->
  <!-- ===================================================================================== -->
  <qos_library name="lockstep">

    <!-- Shared by every lock-step profile: reliable, transient-local (removes the start-up race:
         a reader that matches after step 0 was written still gets it), AUTOMATIC liveliness
         (crash detection is Progress's job), no deadline or lifespan (time is the step counter,
         not the wall clock). -->
    <qos_profile name="Base">
      <topic_qos>
        <reliability>
          <kind>RELIABLE_RELIABILITY_QOS</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL_DURABILITY_QOS</kind></durability>
        <deadline><period><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></period></deadline>
        <lifespan><duration><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></duration></lifespan>
        <latency_budget><duration><sec>0</sec><nanosec>0</nanosec></duration></latency_budget>
        <liveliness>
          <kind>AUTOMATIC_LIVELINESS_QOS</kind>
          <lease_duration><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></lease_duration>
        </liveliness>
        <representation><value><element>XCDR_DATA_REPRESENTATION</element></value></representation>
        <destination_order><kind>BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS</kind></destination_order>
      </topic_qos>
    </qos_profile>

    <!-- Per-step state frames (vehicle, hook, load force, payload, tracks, commands, reference,
         telemetry). Depth D = W + max(L) + 1 (B.1.4): a writer is never more than W steps ahead
         of its slowest consumer, so a reliable KEEP_LAST(D) history never overwrites a frame
         that is still needed. D = 64 covers W + max(L) <= 63, e.g. a pipelined velocity command
         (L_cmd = 17 steps at 60 Hz) with a flow-control window of up to 46 steps. A larger
         window (the recorder's W_rec) needs a profile with a larger depth.
         max_instances 16: two vehicles, up to 16 obstacle sources. -->
    <qos_profile name="Frame" base_name="Base">
      <topic_qos>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>64</depth></history>
        <durability_service>
          <history_kind>KEEP_LAST_HISTORY_QOS</history_kind>
          <history_depth>64</history_depth>
        </durability_service>
        <resource_limits>
          <max_samples>1024</max_samples>
          <max_instances>16</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- Run configuration and wind field: written once by the launcher before step 0; a late
         joiner needs exactly the latest one, so depth 1, one instance (unkeyed types). -->
    <qos_profile name="Config" base_name="Base">
      <topic_qos>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>1</depth></history>
        <durability_service>
          <history_kind>KEEP_LAST_HISTORY_QOS</history_kind>
          <history_depth>1</history_depth>
        </durability_service>
        <resource_limits>
          <max_samples>1</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- The lock-step heartbeat, one instance per roster member (RunConfig's roster holds up
         to 64). Depth 1: a member only needs each peer's latest completed step. No DDS lease:
         the crash detector is the membership's own 2 s lease on Progress arrivals (every member
         re-publishes every 0.5 s; runtime/membership.hpp), which sees a killed and a hung
         process alike (B.1.4 "Death, hang, late join"). A finite liveliness lease here would
         add nothing to it and costs every Fast DDS 2.9 reader a restart of its liveliness timer
         per sample, two wake-ups of its event thread (docs/performance.md). -->
    <qos_profile name="Progress" base_name="Base">
      <topic_qos>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>1</depth></history>
        <durability_service>
          <history_kind>KEEP_LAST_HISTORY_QOS</history_kind>
          <history_depth>1</history_depth>
        </durability_service>
        <liveliness>
          <kind>AUTOMATIC_LIVELINESS_QOS</kind>
          <lease_duration><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></lease_duration>
        </liveliness>
        <resource_limits>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- Decimated viewing frames (cable shape at 20 Hz, one every 50 steps). Depth 16 holds
         800 steps of them, so a recorder with a window of 500 steps (B.1.4) never loses one. -->
    <qos_profile name="View" base_name="Base">
      <topic_qos>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>16</depth></history>
        <durability_service>
          <history_kind>KEEP_LAST_HISTORY_QOS</history_kind>
          <history_depth>16</history_depth>
        </durability_service>
        <resource_limits>
          <max_samples>16</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- Single obstacle tracks (event-driven, keyed by source and track): the latest state of
         each track is what counts, so depth 1 per instance; up to 2048 tracks (the bound of
         ObstacleTrackSet.tracks). -->
    <qos_profile name="Track" base_name="Base">
      <topic_qos>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>1</depth></history>
        <durability_service>
          <history_kind>KEEP_LAST_HISTORY_QOS</history_kind>
          <history_depth>1</history_depth>
        </durability_service>
        <resource_limits>
          <max_samples>2048</max_samples>
          <max_instances>2048</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

  </qos_library>

  <!-- ===================================================================================== -->
  <!-- Asynchronous (wall-clock) runs (dds-runtime.md B.2.2): the newest value wins; staleness -->
  <!-- and silence are detected with deadlines, lifespans and liveliness                    -->
  <!-- ===================================================================================== -->
  <qos_library name="async">

    <qos_profile name="Base">
      <topic_qos>
        <latency_budget><duration><sec>0</sec><nanosec>0</nanosec></duration></latency_budget>
        <representation><value><element>XCDR_DATA_REPRESENTATION</element></value></representation>
        <destination_order><kind>BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS</kind></destination_order>
      </topic_qos>
    </qos_profile>

    <!-- 1 kHz state streams (vehicle, hook, load force, payload). Best effort, depth 1: a repair
         would arrive after the next sample anyway. Deadline 10 ms = 10 periods: B.2.2 suggests 3
         periods, but on this non-real-time 2-core VM scheduling jitter alone reaches several ms,
         so 3 ms would report misses that are not failures. Lifespan 100 ms (B.2.2); AUTOMATIC
         lease 500 ms detects a dead process. Depth 1 per instance, 16 instances. -->
    <qos_profile name="State" base_name="Base">
      <topic_qos>
        <reliability>
          <kind>BEST_EFFORT_RELIABILITY_QOS</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>1</depth></history>
        <durability><kind>VOLATILE_DURABILITY_QOS</kind></durability>
        <deadline><period><sec>0</sec><nanosec>10000000</nanosec></period></deadline>
        <lifespan><duration><sec>0</sec><nanosec>100000000</nanosec></duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC_LIVELINESS_QOS</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
        <resource_limits>
          <max_samples>16</max_samples>
          <max_instances>16</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- Velocity commands (60 Hz). Reliable with a short max_blocking_time (5 ms: a command
         must never stall the controller), depth 1 (only the newest command applies), deadline
         50 ms = 3 periods, lifespan 100 ms. MANUAL_BY_TOPIC with a 150 ms lease: a hung
         controller thread stops asserting, and the autopilot falls back to hover (B.2.2). -->
    <qos_profile name="Command" base_name="Base">
      <topic_qos>
        <reliability>
          <kind>RELIABLE_RELIABILITY_QOS</kind>
          <max_blocking_time><sec>0</sec><nanosec>5000000</nanosec></max_blocking_time>
        </reliability>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>1</depth></history>
        <durability><kind>VOLATILE_DURABILITY_QOS</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <lifespan><duration><sec>0</sec><nanosec>100000000</nanosec></duration></lifespan>
        <liveliness>
          <kind>MANUAL_BY_TOPIC_LIVELINESS_QOS</kind>
          <lease_duration><sec>0</sec><nanosec>150000000</nanosec></lease_duration>
        </liveliness>
        <resource_limits>
          <max_samples>16</max_samples>
          <max_instances>16</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- The payload reference (60 Hz, unkeyed): like a command, but written by the mission
         source, whose liveliness the DDS thread may keep (AUTOMATIC, 500 ms). Deadline 50 ms =
         3 periods. Reliable: the controller must not miss a setpoint step for lack of repair. -->
    <qos_profile name="Reference" base_name="Base">
      <topic_qos>
        <reliability>
          <kind>RELIABLE_RELIABILITY_QOS</kind>
          <max_blocking_time><sec>0</sec><nanosec>5000000</nanosec></max_blocking_time>
        </reliability>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>1</depth></history>
        <durability><kind>VOLATILE_DURABILITY_QOS</kind></durability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <lifespan><duration><sec>0</sec><nanosec>100000000</nanosec></duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC_LIVELINESS_QOS</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
        <resource_limits>
          <max_samples>1</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- Obstacle track sets (60 Hz, one instance per source). Reliable, depth 1 per source,
         transient-local so that a late joiner gets the last picture (B.2.2); deadline 50 ms = 3
         periods at 60 Hz; lifespan 0.5 s (older pictures are not worth delivering); AUTOMATIC
         lease 1 s. -->
    <qos_profile name="Tracks" base_name="Base">
      <topic_qos>
        <reliability>
          <kind>RELIABLE_RELIABILITY_QOS</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>1</depth></history>
        <durability><kind>TRANSIENT_LOCAL_DURABILITY_QOS</kind></durability>
        <durability_service>
          <history_kind>KEEP_LAST_HISTORY_QOS</history_kind>
          <history_depth>1</history_depth>
        </durability_service>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <lifespan><duration><sec>0</sec><nanosec>500000000</nanosec></duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC_LIVELINESS_QOS</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <resource_limits>
          <max_samples>16</max_samples>
          <max_instances>16</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- Single obstacle tracks from external sources (event-driven): reliable, latest state per
         track, transient-local for late joiners. No deadline (events have no period) and no
         lifespan: each track carries its own validity window [valid_from_ns, valid_until_ns].
         AUTOMATIC lease 1 s; up to 2048 tracks. -->
    <qos_profile name="Track" base_name="Base">
      <topic_qos>
        <reliability>
          <kind>RELIABLE_RELIABILITY_QOS</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>1</depth></history>
        <durability><kind>TRANSIENT_LOCAL_DURABILITY_QOS</kind></durability>
        <durability_service>
          <history_kind>KEEP_LAST_HISTORY_QOS</history_kind>
          <history_depth>1</history_depth>
        </durability_service>
        <deadline><period><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></period></deadline>
        <lifespan><duration><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC_LIVELINESS_QOS</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <resource_limits>
          <max_samples>2048</max_samples>
          <max_instances>2048</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- Viewing and recording streams (cable shape 20 Hz, formation telemetry 60 Hz), decimated
         on the writer side (B.2.2). Reliable KEEP_LAST 8: a recorder hiccup of up to 8 samples
         (130 ms at 60 Hz) loses nothing, and a slow viewer can never stall the writer (KEEP_LAST
         overwrites instead of blocking). Volatile: there is nothing to replay. -->
    <qos_profile name="View" base_name="Base">
      <topic_qos>
        <reliability>
          <kind>RELIABLE_RELIABILITY_QOS</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>8</depth></history>
        <durability><kind>VOLATILE_DURABILITY_QOS</kind></durability>
        <deadline><period><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></period></deadline>
        <lifespan><duration><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC_LIVELINESS_QOS</kind>
          <lease_duration><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></lease_duration>
        </liveliness>
        <resource_limits>
          <max_samples>8</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- Run configuration and wind field: reliable, transient-local, the latest one only. -->
    <qos_profile name="Config" base_name="Base">
      <topic_qos>
        <reliability>
          <kind>RELIABLE_RELIABILITY_QOS</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>1</depth></history>
        <durability><kind>TRANSIENT_LOCAL_DURABILITY_QOS</kind></durability>
        <durability_service>
          <history_kind>KEEP_LAST_HISTORY_QOS</history_kind>
          <history_depth>1</history_depth>
        </durability_service>
        <deadline><period><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></period></deadline>
        <lifespan><duration><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC_LIVELINESS_QOS</kind>
          <lease_duration><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></lease_duration>
        </liveliness>
        <resource_limits>
          <max_samples>1</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

    <!-- The health heartbeat in asynchronous runs (sys/Health in B.2.2): reliable,
         transient-local, the latest per member (64 members). MANUAL_BY_TOPIC with a 1 s lease
         and a 1 s deadline: a hung component stops asserting and is reported within a second. -->
    <qos_profile name="Progress" base_name="Base">
      <topic_qos>
        <reliability>
          <kind>RELIABLE_RELIABILITY_QOS</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <history><kind>KEEP_LAST_HISTORY_QOS</kind><depth>1</depth></history>
        <durability><kind>TRANSIENT_LOCAL_DURABILITY_QOS</kind></durability>
        <durability_service>
          <history_kind>KEEP_LAST_HISTORY_QOS</history_kind>
          <history_depth>1</history_depth>
        </durability_service>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
        <lifespan><duration><sec>DURATION_INFINITE_SEC</sec><nanosec>DURATION_INFINITE_NSEC</nanosec></duration></lifespan>
        <liveliness>
          <kind>MANUAL_BY_TOPIC_LIVELINESS_QOS</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <resource_limits>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resource_limits>
      </topic_qos>
    </qos_profile>

  </qos_library>
</dds>
