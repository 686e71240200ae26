<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS profile of the recorder process (ccav_bringup.recorder_node.main): its readers
     acknowledge a writer's heartbeat at once (Fast DDS waits 5 ms by default), so a writer
     frees its history sooner and overflows it (dropping unacknowledged samples) less often.
     Readers keep Fast DDS's default resource limits (at most 5,000 samples): a deeper reader
     history (unlimited, or 10,000) cost the recorder twice the CPU a message and lost more at
     50,000 msg/s (scripts/bench_recorder.py, same-run A/B, docs/scale.md, Benchmarks, "recorder throughput").
     Writers and readers take the memory policies of nodes_fastdds.xml (the launcher sets
     RMW_FASTRTPS_USE_QOS_FROM_XML=1, which makes rmw_fastrtps read them from here). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="ccav_recorder_writer" is_default_profile="true">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="ccav_recorder_reader" is_default_profile="true">
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </heartbeatResponseDelay>
      </times>
    </data_reader>
  </profiles>
</dds>
