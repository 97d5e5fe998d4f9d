INCLUDE 'include_cycle_a.bdf'
