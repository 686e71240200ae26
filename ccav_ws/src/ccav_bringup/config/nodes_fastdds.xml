<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS profile of the graph's nodes (ccav_bringup.launcher.bounded_memory_environment,
     with RMW_FASTRTPS_USE_QOS_FROM_XML=1, which makes rmw_fastrtps take the history memory
     policy and the publication mode from here). Writers keep rmw_fastrtps' own defaults
     (asynchronous publication, preallocated history with reallocation). Readers allocate each
     sample's payload dynamically and free it once taken: with rmw_fastrtps' default
     (preallocated with reallocation) a reader's payload pool grows to the largest message it
     ever received and keeps it, so a few refused 24 MB messages held ~96 MB in a router for
     good (scripts/bench_memory_attack.py, docs/robustness.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="ccav_writer" is_default_profile="true">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="ccav_reader" is_default_profile="true">
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
    </data_reader>
    <!-- The route services' request readers (rmw_fastrtps names a service's request reader
         profile after its DDS topic). Their request types are bounded (ccav_msgs: GetRoute,
         GetRoutes, the TrackRoute goal), so a preallocated history's payloads have the type's
         maximum serialized size, and Fast DDS refuses a larger request at its first fragment,
         before reassembling or delivering it (ReaderHistory::can_change_be_added_nts: "larger
         than the history payload size"), and tells its writer it will never take it. The pool
         keeps each payload it allocated (one per request queued at once, at most the service's
         depth), each holding the largest request it carried. -->
    <data_reader profile_name="rq/ccav/get_routeRequest">
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
      <topic><resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos></topic>
    </data_reader>
    <data_reader profile_name="rq/ccav/get_routesRequest">
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
      <topic><resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos></topic>
    </data_reader>
    <data_reader profile_name="rq/ccav/track_route/_action/send_goalRequest">
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
      <topic><resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos></topic>
    </data_reader>
    <!-- The action's cancel and result requests are of fixed size (a goal id, a stamp). -->
    <data_reader profile_name="rq/ccav/track_route/_action/cancel_goalRequest">
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
      <topic><resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos></topic>
    </data_reader>
    <data_reader profile_name="rq/ccav/track_route/_action/get_resultRequest">
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
      <topic><resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos></topic>
    </data_reader>
  </profiles>
</dds>
