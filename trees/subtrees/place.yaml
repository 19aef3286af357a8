# Blocks "Transfer" and "Placement" of the paper's pipeline figure (its Proposed Solution section, steps
# 3-4): the transit to the target bin along the cached transit motion, then the placement.
#
# The held object's offset under the cup is the one `Pick` measured (`object_from_tool`).
# `CheckGraspFace` also estimates it (`held_object`, the truth in oracle mode); the placements
# keep Pick's offset, the same in both modes (toppling after a wrong face uses the check's).
trees:
  # V1, V2: adaptive push (Algorithm 2): lower to a collision-free pre-push pose raised by h,
  # push along d onto the target, release. ε is the simulated workcell's `push_epsilon`: the
  # paper's 1.25 × the noise level's largest translation (at least 12.5 mm); h is
  # `push_h_fraction` of the object's height (the paper's best, 0.25). Both are root entries so
  # that `tightpack eval --ablation` can override them.
  # The target bin's cloud is captured before Transfer, as the paper senses the goal bin
  # before placing: once the held object is over its target the wrist hides the neighbours on
  # the robot's side from the camera beyond the bin.
  PlaceWithPush:
    Fallback:
      name: place_or_return
      children:
        - Sequence:
            children:
              - CaptureBinCloud: { bin: "{target_bin}", cloud: "{target_cloud}", reason: "{reason}", detail: "{detail}" }
              - Transfer: { target: "{target}", model: "{model}", object_from_tool: "{object_from_tool}", reason: "{reason}", detail: "{detail}" }
              - Fallback:
                  children:
                    - AdaptivePush:
                        target: "{target}"
                        cloud: "{target_cloud}"
                        model: "{model}"
                        bin: "{target_bin}"
                        object_from_tool: "{object_from_tool}"
                        epsilon: "{@push_epsilon}"
                        h_fraction: "{@push_h_fraction}"
                        reason: "{reason}"
                        detail: "{detail}"
                    # red edge "no clearance" (no pre-push pose, but the target's cell is free; the
                    # plan failed before the arm moved and the object still hangs over its target):
                    # the last cell of a row, whose only room is the few millimetres to the walls.
                    # Tight push-place (Algorithm 3) comes in above the neighbours and leans on the
                    # compliant walls. A cell a misplaced object reaches into (`no_room`) is not
                    # forced: that would push the object onto its neighbour.
                    - Sequence:
                        children:
                          - ScriptCondition: { code: "reason == 'no_clearance'" }
                          - TightPushPlace:
                              target: "{target}"
                              cloud: "{target_cloud}"
                              model: "{model}"
                              bin: "{target_bin}"
                              object_from_tool: "{object_from_tool}"
                              epsilon: "{@push_epsilon}"
                              h_fraction: "{@push_h_fraction}"
                              reason: "{reason}"
                              detail: "{detail}"
        # red edge "placement failed" with the object still on the cup (no pre-push pose, a
        # collision on the way down): it goes back into the source bin, and PackOne fails so
        # that the next attempt senses and picks again. Nothing is left hanging on the cup
        # while the tree senses the source bin (nor carried into the next pick).
        - ForceFailure:
            child:
              SubTree: { tree: ReturnHeld, _autoremap: true }
  # The object on the cup back into the source bin: the transit there (Transfer ends above the
  # bin's centre with no held offset, high enough for any offset) and a drop from 12 cm as
  # after a failed topple. Fails with `lost_object` when nothing is held.
  ReturnHeld:
    Sequence:
      children:
        - Transfer: { target: "{@source_bin_pose}", model: "{model}", reason: "{reason}", detail: "{detail}" }
        - SubTree: { tree: DropHeld, _autoremap: true }
  # V4's naive topple: let go of a wrongly picked object above the pile (variant V4), 5 cm
  # higher than a drop at a target so that it clears the pile; the simulated workcell seeds
  # the source bin's pose.
  DropHeld:
    Fallback:
      children:
        - DropAbove: { target: "{@source_bin_pose}", clearance: 0.12, reason: "{reason}", detail: "{detail}" }
        # red edge "drop refused" (a hold the arm cannot carry to the drop pose, as from a
        # side face with the wrist at a joint limit): let go where the arm is, over the pile,
        # rather than carry the object home on the cup.
        - ReleaseInPlace: { object_from_tool: "{object_from_tool}", reason: "{reason}", detail: "{detail}" }
  # V3: release at the target pose from above, no push.
  PlaceFromAbove:
    Fallback:
      name: place_or_return
      children:
        - Sequence:
            children:
              - Transfer: { target: "{target}", model: "{model}", object_from_tool: "{object_from_tool}", reason: "{reason}", detail: "{detail}" }
              - Release: { target: "{target}", model: "{model}", object_from_tool: "{object_from_tool}", reason: "{reason}", detail: "{detail}" }
        - ForceFailure:
            child:
              SubTree: { tree: ReturnHeld, _autoremap: true }
  # V5 baseline: drop from above the target centre, no orientation adjustment. `Transfer` gets
  # no held offset, so it ends above the target's centre with the tool as the pick left it
  # (turning the object into the target's orientation would be the pose-aware pipeline, and
  # for an object held by a side face it asks for a tool pose the arm cannot reach).
  DropAtTarget:
    Sequence:
      children:
        - Transfer: { target: "{target}", model: "{model}", reason: "{reason}", detail: "{detail}" }
        - DropAbove: { target: "{target}", model: "{model}", reason: "{reason}", detail: "{detail}" }
