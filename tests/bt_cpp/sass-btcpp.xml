<?xml version="1.0" encoding="UTF-8"?>
<!-- The default SASS tree as a BehaviorTree.CPP / Groot2 user writes it: unnamed nodes,
     Script and pre/post conditions, _description, remapped and auto-remapped subtrees. -->
<root BTCPP_format="4" main_tree_to_execute="Robot">
  <BehaviorTree ID="Robot" _description="Perceive, assess the needs, serve the lowest unmet one.">
    <ReactiveSequence name="tick">
      <RunOnce then_skip="false">
        <Script code="ticks := 0; arrivals := 0; critical := -1.0" _description="counters of this robot"/>
      </RunOnce>
      <PerceiveWorld task="{task}" self="{self}" tasks="{tasks}" epoch="{epoch}" battery="{battery}" _post="ticks += 1"/>
      <AssessNeeds battery="{battery}" tasks="{tasks}" task="{task}" critical_battery="{critical}" safety_met="{needs/safety}" basic_met="{needs/basic}" capability_met="{needs/capability}" teaming_met="{needs/teaming}"/>
      <NeedsPriority name="needs" safety_met="{needs/safety}" basic_met="{needs/basic}" capability_met="{needs/capability}" teaming_met="{needs/teaming}" active_need="{needs/active}">
        <MoveApart name="safety"/>
        <HoldPosition name="basic" stage="basic" task="{task}"/>
        <ReleaseTask name="capability" task="{task}"/>
        <RestartOnChange name="teaming" epoch="{epoch}">
          <Sequence name="mission" _description="select a task, take a formation vertex, go there">
            <SubTree ID="Stage" name="selection" self="{self}" tasks="{tasks}" epoch="{epoch}" task="{task}" group="{group}" stage="selection"/>
            <SubTree ID="FormationStage" name="formation" self="{self}" tasks="{tasks}" epoch="{epoch}" task="{task}" goal="{goal}"/>
            <SubTree ID="Routing" name="routing" _autoremap="true"/>
            <PerformTask tasks="{tasks}" task="{task}"/>
          </Sequence>
        </RestartOnChange>
        <Idle name="upgrade"/>
      </NeedsPriority>
    </ReactiveSequence>
  </BehaviorTree>

  <BehaviorTree ID="Stage" _description="Selection: negotiate the priority queue, then execute.">
    <Sequence>
      <ResetNegotiation level="{level}"/>
      <Fallback name="negotiation">
        <RetryUntilSuccessful num_attempts="6">
          <Sequence name="attempt">
            <CommunicateState self="{self}" epoch="{epoch}" topic="{stage}" data="{data}" complete="{data_complete}"/>
            <PlanSelection data="{data}" tasks="{tasks}" level="{level}" queue="{queue}" plan="{plan}" ranked="{ranked}"/>
            <Negotiate queue="{queue}" plan="{plan}" epoch="{epoch}" level="{level}" topic="selection-queue" received="{received}" complete="{complete}"/>
            <Agree queue="{queue}" plan="{plan}" received="{received}" complete="{complete}" level="{level}" stage="{stage}" epoch="{epoch}" next_level="{level}"/>
          </Sequence>
        </RetryUntilSuccessful>
        <AdoptOwnPlan stage="{stage}"/>
      </Fallback>
      <ExecuteSelection ranked="{ranked}" tasks="{tasks}" task="{task}" group="{group}"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="FormationStage">
    <Sequence>
      <ResetNegotiation level="{level}"/>
      <Fallback name="negotiation">
        <RetryUntilSuccessful num_attempts="6">
          <Sequence name="attempt">
            <CommunicateState self="{self}" epoch="{epoch}" topic="formation" group="{task}" data="{data}" complete="{data_complete}"/>
            <PlanFormation data="{data}" tasks="{tasks}" task="{task}" level="{level}" queue="{queue}" plan="{plan}" ranked="{ranked}"/>
            <Negotiate queue="{queue}" plan="{plan}" epoch="{epoch}" level="{level}" topic="formation-queue" group="{task}" received="{received}" complete="{complete}"/>
            <Agree queue="{queue}" plan="{plan}" received="{received}" complete="{complete}" level="{level}" stage="formation" epoch="{epoch}" group="{task}" next_level="{level}"/>
          </Sequence>
        </RetryUntilSuccessful>
        <AdoptOwnPlan stage="formation"/>
      </Fallback>
      <ExecuteFormation ranked="{ranked}" tasks="{tasks}" task="{task}" goal="{goal}"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="Routing">
    <ReactiveFallback>
      <IsAtGoal goal="{goal}" _onSuccess="arrivals += 1"/>
      <KeepRunningUntilFailure>
        <Sequence name="route_cycle">
          <PlanRoute goal="{goal}" self="{self}" proposal="{proposal}"/>
          <CommunicateRoute proposal="{proposal}" conflict_set="{conflict_set}" others="{others}"/>
          <ResetNegotiation level="{level}"/>
          <Fallback name="negotiation">
            <RetryUntilSuccessful num_attempts="4">
              <Sequence name="attempt">
                <NegotiateRoute conflict_set="{conflict_set}" level="{level}" queue="{queue}" received="{received}" complete="{complete}"/>
                <Agree queue="{queue}" received="{received}" complete="{complete}" level="{level}" stage="routing" epoch="{epoch}" next_level="{level}"/>
              </Sequence>
            </RetryUntilSuccessful>
            <AdoptOwnPlan stage="routing"/>
          </Fallback>
          <ExecuteRoute conflict_set="{conflict_set}" others="{others}" queue="{queue}"/>
        </Sequence>
      </KeepRunningUntilFailure>
    </ReactiveFallback>
  </BehaviorTree>

  <TreeNodesModel>
    <SubTree ID="Stage">
      <input_port name="self" description="robot datum"/>
      <input_port name="tasks" description="released tasks"/>
      <input_port name="epoch" description="plan epoch"/>
      <input_port name="stage" description="the stage's name (its topic)"/>
      <output_port name="task" description="task id"/>
      <output_port name="group" description="group members"/>
    </SubTree>
    <SubTree ID="FormationStage">
      <input_port name="self" description="robot datum"/>
      <input_port name="tasks" description="released tasks"/>
      <input_port name="epoch" description="plan epoch"/>
      <input_port name="task" description="task id"/>
      <output_port name="goal" description="formation vertex"/>
    </SubTree>
  </TreeNodesModel>
</root>
