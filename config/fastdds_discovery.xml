<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS participant defaults for this project's graphs (scripts/env.sh points
  FASTRTPS_DEFAULT_PROFILES_FILE here unless you set it). Only discovery timing changes:
  a participant repeats its announcement every 0.5 s instead of every 3 s, so that a node
  that came up after another's first announcements finds it within a second. On a 2-core
  host, where seven nodes start at once, the default period left a session waiting 3-5 s
  for DDS before its simulated time could start. Which hosts take part is still decided
  by ROS_AUTOMATIC_DISCOVERY_RANGE (LOCALHOST here).
-->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <participant profile_name="shared_control_discovery" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
