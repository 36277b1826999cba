<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Participant profiles: transports and discovery. Pick one with - -dds-profile or
  BEATSYNC_DDS_PROFILE.
    single_host   every node on one machine, and every test: shared memory plus UDPv4 bound
                  to 127.0.0.1 only, builtin transports off. No packet leaves the host.
    imaging_cart  the imaging cart of a two-cart deployment: shared memory inside the cart,
                  UDPv4 on the cart link only; simple discovery over the link's multicast
                  (the cart's own participants hear it too).
    robot_cart    the robot cart of a two-cart deployment, the same way.
    single_host_observer, robot_cart_observer
                  a participant that only watches (the console, deploy/manifests/console.yaml):
                  the same as single_host or robot_cart without shared memory, over UDPv4 alone.
    single_host_controller, robot_cart_controller, robot_cart_ds_controller
                  the primary and standby controllers: the same without shared memory, so that
                  a controller killed at any moment leaves no port lock for the other's inputs
                  to wait on.
    imaging_cart_ds, robot_cart_ds
                  the carts discovering through two Fast DDS discovery servers, one per cart
                  (deploy/manifests/*-cart-ds.yaml start them), instead of simple discovery.
  The cart link addresses (10.42.0.1 imaging, 10.42.0.2 robot) are the ones
  deploy/netns/two-carts.sh creates; edit them for a real bench (docs/operations.md).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>shm_large</transport_id>
        <type>SHM</type>
        <!-- Room for a few 640x480 frames in flight. -->
        <segment_size>8388608</segment_size>
      </transport_descriptor>
      <!-- shm_frames: the segment of a participant that writes frames (the *_frames profiles,
           the simulator's or a scanner node's). A reader killed while it lived keeps
           descriptors of the writer's buffers in its port's queue (up to 512, each a 64 KB
           fragment of a frame) until its participant's lease ends; in an 8 MiB segment those
           left no room, and the writer's frames reached no reader at all while the restarted
           reader ran, in 7 of 32 restarts (docs/results.md, "A restarted imaging node that
           never tracked"). 64 MiB holds a dead port's full queue and the live frames beside it. -->
      <transport_descriptor>
        <transport_id>shm_frames</transport_id>
        <type>SHM</type>
        <segment_size>67108864</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <!-- The observer's (the console's): a frame (300 KB, in 64 KB datagrams) arrives whole only
           if the socket can hold it; the kernel caps this at net.core.rmem_max. -->
      <transport_descriptor>
        <transport_id>udp_loopback_observer</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>udp_imaging_cart</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.42.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>udp_robot_cart</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.42.0.2</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>udp_robot_cart_observer</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <address>10.42.0.2</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="single_host">
      <rtps>
        <userTransports>
          <transport_id>shm_large</transport_id>
          <transport_id>udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- A participant that vanishes (SIGKILL) is forgotten after 3 s. -->
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <!-- Re-announce every 500 ms: bounds how long a late joiner waits to match. -->
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- single_host_frames: single_host for the participant that writes us/frame (shm_frames). -->
    <participant profile_name="single_host_frames">
      <rtps>
        <userTransports>
          <transport_id>shm_frames</transport_id>
          <transport_id>udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- A participant that vanishes (SIGKILL) is forgotten after 3 s. -->
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <!-- Re-announce every 500 ms: bounds how long a late joiner waits to match. -->
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- single_host_observer: a participant that only watches (the console), over UDP on
         127.0.0.1 alone. A shared-memory reader's reception thread holds its port's lock (no
         priority inheritance) while it takes a sample: at normal scheduling, preempted by a
         browser, it held up the real-time writers pushing into that port. Over UDP a writer's
         send never waits for the observer. -->
    <participant profile_name="single_host_observer">
      <rtps>
        <userTransports>
          <transport_id>udp_loopback_observer</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- single_host_controller: the controllers' (each the other's hot standby), over UDP on
         127.0.0.1 alone. A process killed while one of its threads holds the lock of one of its
         shared-memory ports leaves the lock taken, and every write that delivers to that port
         waits out the lock's 1000 ms timeout, holding its participant's other writes behind it
         (docs/results.md, "A write that waits"). Every input of the standby (robot/state,
         motion/predicted, us/poi, surgeon/command, safety/mode) comes from a writer that also
         delivers to the primary: with shared-memory ports, the primary killed at the wrong moment
         held the standby's inputs for that second, and the takeover with them. A controller
         without shared memory has no port to leave locked. -->
    <participant profile_name="single_host_controller">
      <rtps>
        <userTransports>
          <transport_id>udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="imaging_cart">
      <rtps>
        <userTransports>
          <transport_id>shm_large</transport_id>
          <transport_id>udp_imaging_cart</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- imaging_cart_frames: imaging_cart for the participant that writes us/frame (shm_frames). -->
    <participant profile_name="imaging_cart_frames">
      <rtps>
        <userTransports>
          <transport_id>shm_frames</transport_id>
          <transport_id>udp_imaging_cart</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="robot_cart">
      <rtps>
        <userTransports>
          <transport_id>shm_large</transport_id>
          <transport_id>udp_robot_cart</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- robot_cart_controller: the controllers on the robot cart, over the cart link's UDP
         alone (why: single_host_controller). -->
    <participant profile_name="robot_cart_controller">
      <rtps>
        <userTransports>
          <transport_id>udp_robot_cart</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- robot_cart_observer: the console on the robot cart, over the cart link's UDP alone
         (why: single_host_observer). -->
    <participant profile_name="robot_cart_observer">
      <rtps>
        <userTransports>
          <transport_id>udp_robot_cart_observer</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- imaging_cart_ds: the same cart, discovering through the two discovery servers (one per
         cart, every node a client of both) instead of announcing itself to the other cart. -->
    <participant profile_name="imaging_cart_ds">
      <rtps>
        <userTransports>
          <transport_id>shm_large</transport_id>
          <transport_id>udp_imaging_cart</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <!-- fastdds discovery -i 0 -l 10.42.0.1 -p 11811, on the imaging cart -->
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>10.42.0.1</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
            <!-- fastdds discovery -i 1 -l 10.42.0.2 -p 11811, on the robot cart -->
            <RemoteServer prefix="44.53.01.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>10.42.0.2</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
            <!-- How often a client pings a server it has not yet heard from. -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>100000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- imaging_cart_ds_frames: imaging_cart_ds for the participant that writes us/frame (shm_frames). -->
    <participant profile_name="imaging_cart_ds_frames">
      <rtps>
        <userTransports>
          <transport_id>shm_frames</transport_id>
          <transport_id>udp_imaging_cart</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <!-- fastdds discovery -i 0 -l 10.42.0.1 -p 11811, on the imaging cart -->
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>10.42.0.1</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
            <!-- fastdds discovery -i 1 -l 10.42.0.2 -p 11811, on the robot cart -->
            <RemoteServer prefix="44.53.01.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>10.42.0.2</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
            <!-- How often a client pings a server it has not yet heard from. -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>100000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- robot_cart_ds: the same cart, discovering through the two discovery servers (one per
         cart, every node a client of both) instead of announcing itself to the other cart. -->
    <participant profile_name="robot_cart_ds">
      <rtps>
        <userTransports>
          <transport_id>shm_large</transport_id>
          <transport_id>udp_robot_cart</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <!-- fastdds discovery -i 0 -l 10.42.0.1 -p 11811, on the imaging cart -->
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>10.42.0.1</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
            <!-- fastdds discovery -i 1 -l 10.42.0.2 -p 11811, on the robot cart -->
            <RemoteServer prefix="44.53.01.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>10.42.0.2</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
            <!-- How often a client pings a server it has not yet heard from. -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>100000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- robot_cart_ds_controller: robot_cart_ds for the controllers, over the cart link's UDP
         alone (why: single_host_controller). -->
    <participant profile_name="robot_cart_ds_controller">
      <rtps>
        <userTransports>
          <transport_id>udp_robot_cart</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <!-- fastdds discovery -i 0 -l 10.42.0.1 -p 11811, on the imaging cart -->
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>10.42.0.1</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
            <!-- fastdds discovery -i 1 -l 10.42.0.2 -p 11811, on the robot cart -->
            <RemoteServer prefix="44.53.01.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>10.42.0.2</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
            <!-- How often a client pings a server it has not yet heard from. -->
            <clientAnnouncementPeriod><sec>0</sec><nanosec>100000000</nanosec></clientAnnouncementPeriod>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
