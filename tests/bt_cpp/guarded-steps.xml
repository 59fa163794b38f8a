<?xml version="1.0" encoding="UTF-8"?>
<!-- BT.CPP built-ins as Groot2 draws them: a mode switch, a memory sequence, a guarded step,
     a timeout, and a subtree with a literal remap and one auto-remapped. -->
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main" _description="Count steps in the mode the blackboard says.">
    <Sequence>
      <RunOnce then_skip="false">
        <Script code="mode := 'walk'; steps := 0; rests := 0; limit := 3"/>
      </RunOnce>
      <Switch2 variable="{mode}" case_1="walk" case_2="rest" _description="what to do now">
        <SubTree ID="Step" name="walk" amount="1" _autoremap="true"/>
        <Script name="rest" code="rests += 1; mode := 'walk'"/>
        <AlwaysFailure name="unknown_mode"/>
      </Switch2>
      <Timeout msec="60000">
        <SequenceWithMemory>
          <ScriptCondition code="steps &lt;= limit || mode == 'rest'"/>
          <Precondition if="steps &gt;= limit" else="SUCCESS">
            <Script code="mode := 'rest'"/>
          </Precondition>
        </SequenceWithMemory>
      </Timeout>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Step">
    <Sequence _description="one step, if allowed">
      <ScriptCondition code="steps &lt; 100" _onFailure="mode := 'stop'"/>
      <Script code="steps += 1" _successIf="amount == '0'"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="Step">
      <input_port name="amount" default="1" description="steps per tick"/>
    </SubTree>
  </TreeNodesModel>
</root>
