; A hand-written walking controller for Karl Sims' five-box creature.
; Used by tests/interp/test_controller_file.cpp: each (expect ...) entry in
; the meta form gives input values (unlisted inputs are 0) and the value
; every DOF's genome must produce on them (checked with eval_reference).

(controller
  (creature sims)
  (operators + - * / abs iflz > <)   ; the thesis's set
  (constants -5 5)

  ; shoulders swing against each other, switching at 0.1 rad
  (dof left-shoulder-z
       (* 0.5 (iflz (- (angle z left-shoulder) 0.1)
                    1
                    -1)))
  (dof left-shoulder-y (* (abs (pos y root)) .25))
  (dof left-elbow (/ time 0))          ; protected division: always 1
  (dof right-shoulder-z (- 0 (* 5e-1 (iflz (- (angle z right-shoulder) +0.1) 1 -1))))
  (dof right-shoulder-y (+ (> (pos x root) 0) (< (pos z root) -1)))
  (dof right-elbow 0.5)

  (meta
    (fitness 3.21)
    (generation 42)
    (seed 7)
    (parents 12 40)
    (note hand-written walker)
    (expect (inputs (time 1.5) ((pos x root) 0.2) ((pos y root) -0.8) ((pos z root) -2)
                    ((angle z left-shoulder) 0.3) ((angle z right-shoulder) -0.4))
            (outputs (left-shoulder-z -0.5) (left-shoulder-y 0.2) (left-elbow 1)
                     (right-shoulder-z -0.5) (right-shoulder-y 2) (right-elbow 0.5)))
    (expect (inputs ((angle z left-shoulder) -1))
            (outputs (left-shoulder-z 0.5) (left-shoulder-y 0) (left-elbow 1)
                     (right-shoulder-z -0.5) (right-shoulder-y 0) (right-elbow 0.5)))))
