<?xml version="1.0" encoding="UTF-8" ?>
<!--
  safety/mode: the mode every node obeys. Reliable and transient-local so that a node joining
  late gets the current mode at once; republished at 10 Hz, so a silent safety monitor is a
  missed deadline within 300 ms.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- safety/mode: TRACKING / FEEDBACK_ONLY / RETRACT / ESTOP with the reason -->
    <data_writer profile_name="safety/mode">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>0</sec><nanosec>300000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>600000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>300000000</nanosec></announcement_period></liveliness>
      </qos>
      <!-- A lost mode change is repaired within 20 ms, not the 3 s default. -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="safety/mode">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>0</sec><nanosec>300000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>600000000</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
  </profiles>
</dds>
