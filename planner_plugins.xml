<library path="lib/libonline_coverage_planner_plugins">
  <class name="online_coverage/AStar" type="online_coverage::AStarPlanner"
         base_class_type="online_coverage::BacktrackingPlanner">
    <description>A* on the tile graph (8-connected, no corner cutting); raw grid path, as the paper's A* column.</description>
  </class>
  <class name="online_coverage/AStarSPT" type="online_coverage::AStarSPTPlanner"
         base_class_type="online_coverage::BacktrackingPlanner">
    <description>A*SPT (Viet et al.'s BA*): A* followed by line-of-sight smoothing with the robot's disc.</description>
  </class>
  <class name="online_coverage/DStarLite" type="online_coverage::DStarLitePlanner"
         base_class_type="online_coverage::BacktrackingPlanner">
    <description>D* Lite (Koenig and Likhachev); keeps its search between queries with the same goal and repairs it when tiles change.</description>
  </class>
  <class name="online_coverage/TWPS" type="online_coverage::TWPSPlanner"
         base_class_type="online_coverage::BacktrackingPlanner">
    <description>Two-Way Proximity Search (Khan et al. 2017): greedy forward and reverse passes, breadth-first fallback, line-of-sight smoothing.</description>
  </class>
  <class name="online_coverage/TWPSAStar" type="online_coverage::TWPSAStarPlanner"
         base_class_type="online_coverage::BacktrackingPlanner">
    <description>TWPS with A* instead of the breadth-first fallback when both greedy passes are trapped (this package's improvement).</description>
  </class>
</library>
