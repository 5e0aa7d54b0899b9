<?xml version="1.0" encoding="UTF-8" ?>
<!--
  DSAA QoS classes (docs/qos.md). Services pick writer/reader QoS by profile name; the same
  name is defined for both sides so offered and requested QoS always match.
    sensor_fast     nav/state 50 Hz: best effort, keep last 1, deadline 0.2 s
    image           camera images: best effort, keep last 2, deadline 0.3 s, data sharing
    event_reliable  EO requests/measurements, camera frame truth: reliable, keep last 50
    scan            radar scans (1 per sweep): as event_reliable, deadline 3 s
    command         GCS commands, sim control: as event_reliable, readers ask no lease (any vendor's sender)
    state_reliable  tracks, threats 10 Hz: reliable, keep last 5, deadline 0.5 s
    truth           simulation truth 50 Hz: reliable, keep last 20 (the recorder loses nothing), deadline 0.2 s
  Every writer but latched's offers liveliness MANUAL_BY_TOPIC, lease 0.75 s, asserted by its
  samples and every 0.2 s by the runtime (runtime::Participant); every reader but image's,
  command's, latched's and the recorder's asks for it (a transient-local latched writer offering
  MANUAL_BY_TOPIC lost the single sample it wrote at start): a reader learns within 0.75 s that its writer's process is gone
  (counter liveliness_lost.<topic>), a deadline reader that a stream stopped
  (deadline_missed.<topic>). Not AUTOMATIC: Fast DDS 2.9.1 lets any participant's automatic
  assertion keep every remote automatic writer alive (eProsima/Fast-DDS#4373). docs/qos.md.
    latched         camera info, manoeuvre command, sim status: reliable, transient local, last 1
    health          heartbeats: reliable, transient local, keep last 1 per service (keyed), liveliness lease 0.75 s
    recorder        what the recorder's readers use: keep last 200 (images: recorder_image, 4)
  Every reliable writer heartbeats every 0.2 s while a sample is unacknowledged (Fast DDS's
  default is 3 s): the last sample of a burst that a reader missed is repaired within 0.2 s.
  Deployment variants (other boxes, containers) change only the participant profile:
    dsaa_participant      one box: UDP on the loopback (the default); images by data sharing
    dsaa_participant_shm  one box, with Fast DDS's shared-memory transport too (opt-in: two
                          failure modes of 2.9.1, docs/reliability.md)
    dsaa_participant_udp  separate boxes: UDP only, on the interfaces of dds.interfaces
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- Transports. No profile sends on an interface it does not list: Fast DDS's built-in
         transports (UDP on every interface) are never used, and the runtime refuses a UDP
         transport without an interface whitelist (services/runtime, dds.interfaces). Fast DDS
         2.9 whitelists take IPv4 addresses, not interface names: the runtime resolves names. -->
    <transport_descriptors>
      <!-- shared memory between the processes of one box (the plain image types go by data
           sharing, which needs no transport) -->
      <transport_descriptor>
        <transport_id>dsaa_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <!-- UDP on the loopback only: how foreign participants on the box (Cyclone, ROS 2 tools)
           and SPDP multicast discovery reach the services -->
      <transport_descriptor>
        <transport_id>dsaa_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
      <!-- UDP on the box's link: the whitelist is dds.interfaces (env DSAA_DDS_INTERFACES),
           which the runtime requires with this transport -->
      <transport_descriptor>
        <transport_id>dsaa_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Both participant profiles: a 6 s lease (1 s announcements), so a dead peer is noticed
         within seconds; no multicast locators of remote participants (max_multicast_locators
         0): user traffic to every remote reader goes to its unicast locators. Fast DDS 2.9.1
         aborts a writer (OutputTrafficManager.hpp:87) that sends to a reader's unicast locator
         it never opened a channel for, which its multicast selection causes when two foreign
         readers share a multicast locator (docs/qos.md, "Foreign readers"). -->

    <!-- One box: UDP on the loopback. The default. The plain image types still travel by data
         sharing (the writer's pool in shared memory, no transport). Fast DDS's shared-memory
         transport is not used by default: in 2.9.1 a participant that replaces a dead one can
         reopen its port segment while live peers keep writing into the old one (the new process
         then never hears them: seen in test_integration_faults and test_gcs_mavlink_link;
         consistent with eProsima/Fast-DDS#4728), and a receiver killed inside its port's
         mutex makes the next sender abort (boost interprocess_exception "owner died without
         unlocking?"). The cost, measured: +0.02-0.05 ms on the EO request/answer round trip
         (docs/reliability.md). -->
    <participant profile_name="dsaa_participant" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>dsaa_udp_loopback</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <allocation>
          <remote_locators><max_unicast_locators>4</max_unicast_locators><max_multicast_locators>0</max_multicast_locators></remote_locators>
        </allocation>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>6</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- One box with the shared-memory transport as well (opt-in; see the default's comment). -->
    <participant profile_name="dsaa_participant_shm">
      <rtps>
        <userTransports>
          <transport_id>dsaa_shm</transport_id>
          <transport_id>dsaa_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <allocation>
          <remote_locators><max_unicast_locators>4</max_unicast_locators><max_multicast_locators>0</max_multicast_locators></remote_locators>
        </allocation>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>6</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Separate boxes (network namespaces, containers): UDP only, on the interfaces named in
         dds.interfaces, so traffic really crosses the link (deploy/compose, tests/netns). -->
    <participant profile_name="dsaa_participant_udp">
      <rtps>
        <userTransports><transport_id>dsaa_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <allocation>
          <remote_locators><max_unicast_locators>4</max_unicast_locators><max_multicast_locators>0</max_multicast_locators></remote_locators>
        </allocation>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>6</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- nav/state -->
    <data_writer profile_name="sensor_fast">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="sensor_fast">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- camera images -->
    <data_writer profile_name="image">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
        <deadline><period><sec>0</sec><nanosec>300000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="image">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
        <deadline><period><sec>0</sec><nanosec>300000000</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- eo/requests, eo/measurements, camera frame truth: events (no deadline: they come when there is something to say) -->
    <data_writer profile_name="event_reliable">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="event_reliable">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- radar/plots: one scan per sweep (radar_sim.model.scan_period_s 1 s): deadline 3 s -->
    <data_writer profile_name="scan">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <deadline><period><sec>3</sec><nanosec>0</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="scan">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>3</sec><nanosec>0</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- gcs/commands, sim/control: commands from anyone allowed to send them (DDS Security's
         grants, docs/security.md), other vendors' tools included: the reader asks for no lease,
         so a writer offering none (Cyclone's default) still matches -->
    <data_writer profile_name="command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- tracks, threats -->
    <data_writer profile_name="state_reliable">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="state_reliable">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- sim/truth -->
    <data_writer profile_name="truth">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="truth">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- camera info, avoid/command, sim/status -->
    <data_writer profile_name="latched">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="latched">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- health (keyed by service: keep last 1 per instance) -->
    <data_writer profile_name="health">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- Fast DDS defaults to 10 instances: one per service is needed (the main topology has 14) -->
        <resourceLimitsQos><max_samples>128</max_samples><max_instances>128</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <!-- a service that stops asserting liveliness for 0.75 s (killed, hung, cut off) is lost:
             the gateway reports it dead (docs/qos.md "Liveliness and deadline") -->
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="health">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>128</max_samples><max_instances>128</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>750000000</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- the recorder: deep history so bursts are never overwritten before they are stored;
         best-effort topics (nav/state, images) need recorder_best_effort: a reliable reader
         does not match a best-effort writer -->
    <data_reader profile_name="recorder">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="recorder_latched">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos><max_samples>25600</max_samples><max_instances>128</max_instances><max_samples_per_instance>200</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="recorder_best_effort">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- camera images (1.2 MB visible, 150 kB thermal): a shallow history; the recorder keeps
         only every Nth frame anyway (recorder.image_keep_every) -->
    <data_reader profile_name="recorder_image">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
