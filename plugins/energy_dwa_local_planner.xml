<!-- The energy-aware DWA as a move_base local planner: base_local_planner: energy_dwa_local_planner/EnergyDWAPlannerROS -->
<library path="lib/libenergy_dwa_planner_ros">
  <class name="energy_dwa_local_planner/EnergyDWAPlannerROS" type="edwa::EnergyDWAPlannerROS"
         base_class_type="nav_core::BaseLocalPlanner">
    <description>
      Dynamic Window Approach local planner for load-carrying differential-drive SGVs whose cost adds the
      electrical energy of each candidate trajectory, for the load's mass and centre of mass
      (Mohammadpour et al., IEEE Access 2022). Takes dwa_local_planner's parameters.
    </description>
  </class>
</library>
