<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Event topics: every sample matters. Reliable, a short history; the deadline catches a source
  that stopped (no QRS for 3 s is asystole or a dead detector, not silence).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- ecg/wave: P, QRS and T detections, about 3 per beat -->
    <data_writer profile_name="ecg/wave">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>3</sec><nanosec>0</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration><announcement_period><sec>1</sec><nanosec>500000000</nanosec></announcement_period></liveliness>
      </qos>
      <!-- A lost wave is repaired on the next heartbeat: 20 ms, not the 3 s default (a lossy cart link held the waves behind one lost for 3 s). -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="ecg/wave">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>3</sec><nanosec>0</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
    <!-- security/event: refused authentications and unauthorised writers, as the safety monitor learns of them -->
    <data_writer profile_name="security/event">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <!-- A recorder started late still gets the last 32. -->
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration><announcement_period><sec>1</sec><nanosec>500000000</nanosec></announcement_period></liveliness>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="security/event">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
    <!-- heart/state: cardiac state machine, on change and at 10 Hz -->
    <data_writer profile_name="heart/state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period></liveliness>
      </qos>
      <!-- A lost state is repaired within 50 ms. -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="heart/state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
    <!-- health: per-node health at 2 Hz (keyed by node) -->
    <data_writer profile_name="health">
      <!-- Depth 8: a reliable writer keeps a sample until every reader (every node reads health)
           has it; with depth 1 a reader still matching lost one in a run. -->
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec><nanosec>500000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration><announcement_period><sec>1</sec><nanosec>500000000</nanosec></announcement_period></liveliness>
      </qos>
      <!-- A lost report is repaired within 200 ms. -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="health">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- One instance per node (health is keyed by node), up to 64 nodes: Fast DDS keeps 10 by
             default, and an eleventh node's health was never taken. -->
        <resourceLimitsQos><max_samples>64</max_samples><max_instances>64</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec><nanosec>500000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
    <!-- clock/request, clock/reply: the clock offsets between hosts (NTP's four
         stamps, beatsync/common/dds/clock_sync.hpp). Best effort: a lost exchange is one fewer in
         the estimator's window, never worth a repair that would come late and be dropped as a
         slow round trip. The estimates go out in each node's health sample. -->
    <data_writer profile_name="clock/request">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration><announcement_period><sec>1</sec><nanosec>500000000</nanosec></announcement_period></liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="clock/request">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
    <data_writer profile_name="clock/reply">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration><announcement_period><sec>1</sec><nanosec>500000000</nanosec></announcement_period></liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="clock/reply">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
  </profiles>
</dds>
