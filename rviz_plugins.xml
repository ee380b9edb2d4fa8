<library path="lib/libonline_coverage_rviz">
  <class name="online_coverage/CoveragePanel" type="online_coverage::CoveragePanel" base_class_type="rviz::Panel">
    <description>Live online coverage status (state, coverage, regions, backtracks, lengths, planner statistics,
      scans) with the backtracking planner and criterion chooser and Apply / Reset / Snapshot buttons that call
      the coverage nodelet's ~configure, ~reset and ~snapshot services.</description>
  </class>
</library>
