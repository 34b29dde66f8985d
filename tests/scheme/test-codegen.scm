;;; Champions as code: controller->c compiled by the system C compiler, and
;;; controller->procedure, give genome-eval's values bit for bit, on random inputs and on the
;;; protected operators' edge cases (tiny divisors, the value clamp, signed zeros, non-finite
;;; inputs).
(use-modules (srfi srfi-64) (srfi srfi-1) (rnrs bytevectors) (ice-9 textual-ports) (ice-9 format)
             (evomotion) (harness))

(test-begin "codegen")

(define (bits x)
  "The IEEE bit pattern of the flonum X, an exact integer."
  (let ((bv (make-bytevector 8)))
    (bytevector-ieee-double-set! bv 0 x (endianness little))
    (bytevector-u64-ref bv 0 (endianness little))))

(define all-ops (operator-set (known-operators) #:constants '(-5 5) #:inputs '(x y z w)))

(define edge-genomes
  ;; Each exercises one protected semantics on the edge inputs below.
  '("(/ x y)" "(/ x (- y z))" "(* x y)" "(+ x y)" "(- x y)" "(* (* x x) (* y y))"
    "(min x y)" "(max x y)" "(min y x)" "(neg x)" "(abs x)" "(iflz x y z)" "(iflz (neg x) y z)"
    "(> x y)" "(< x y)" "(sin x)" "(cos (* x 1000))" "(/ 1 (- x x))" "(* x -0)" "(+ -0 x)"
    "(/ (sin x) (cos y))" "(tanh x)" "(tanh (* x y))" "(iflz (- x y) (/ z w) (* z w))" "(max (neg x) (min y -0))" "x" "2.5"))

(define edge-values
  (list 0.0 -0.0 1e-9 -1e-9 9.999999999999999e-10 1e-10 -5e-10 1e-300 -1e-300 5e-324
        1e12 -1e12 999999999999.9999 2e12 -3e12 1e300 -1e300 +inf.0 -inf.0 +nan.0
        1.0 -1.0 0.5 3.141592653589793 -2.5 1e6 1e-6))

(define rng (seed->random-state 18))

(define (random-input)
  (if (< (random 1.0 rng) 0.4)
      (list-ref edge-values (random (length edge-values) rng))
      (* (- (random 2.0 rng) 1.0) (expt 10.0 (- (random 16 rng) 6)))))

(define (random-rows n width)
  (map (lambda (i) (map (lambda (j) (random-input)) (iota width))) (iota n)))

(define (expression-controller genomes)
  "A controller with one DOF per genome text, over all-ops."
  (make-controller (map (lambda (text i) (cons (string->symbol (format #f "d~a" i)) (string->genome text all-ops)))
                        genomes (iota (length genomes)))
                   #:creature 'expression))

(define random-controller*
  ;; 40 random genomes over every primitive, up to 40 nodes each.
  (make-controller (map (lambda (i) (cons (string->symbol (format #f "r~a" i))
                                          (random-genome all-ops #:seed i #:method 'ramped #:limit 7
                                                         #:limit-type 'depth)))
                        (iota 40))
                   #:creature 'expression))

(define walker (read-controller (string-append (dirname (dirname (or (getenv "EVO_TEST_DATA") "tests/data")))
                                               "/examples/gallery/walker.gp")))

(define (reference-bits controller rows)
  "genome-eval's values of every DOF of CONTROLLER on each row, as bit patterns."
  (map (lambda (row)
         (map (lambda (dof) (bits (genome-eval (controller-genome controller dof) row)))
              (controller-dofs controller)))
       rows))

(define driver "#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
void evomotion_controller(const double *inputs, double *outputs);
int main(int argc, char **argv) {
  if (argc != 4) return 2;
  int n = atoi(argv[1]), width = atoi(argv[2]), dofs = atoi(argv[3]);
  double *in = malloc(sizeof(double) * (width ? width : 1)), *out = malloc(sizeof(double) * dofs);
  for (int r = 0; r < n; ++r) {
    for (int i = 0; i < width; ++i) {
      unsigned long long b;
      if (scanf(\"%llx\", &b) != 1) return 2;
      uint64_t u = b;
      memcpy(&in[i], &u, 8);
    }
    evomotion_controller(in, out);
    for (int d = 0; d < dofs; ++d) {
      uint64_t u;
      memcpy(&u, &out[d], 8);
      printf(\"%llx%c\", (unsigned long long)u, d + 1 == dofs ? '\\n' : ' ');
    }
  }
  return 0;
}
")

(define cc (or (getenv "EVO_CC") "cc"))

(define (compiled-bits controller rows name)
  "The values the C function controller->c writes for CONTROLLER give on ROWS, compiled with
the system compiler as evomotion is built (-ffp-contract=off), as bit patterns."
  (let* ((c-file (temp-file (string-append name ".c")))
         (driver-file (temp-file "driver.c"))
         (exe (temp-file name))
         (in-file (temp-file (string-append name ".in")))
         (out-file (temp-file (string-append name ".out")))
         (width (length (operator-set-inputs (controller-operators controller)))))
    (test-equal (string-append name ": controller->c returns the file") c-file (controller->c controller c-file))
    (call-with-output-file driver-file (lambda (port) (display driver port)))
    (call-with-output-file in-file
      (lambda (port)
        (for-each (lambda (row) (for-each (lambda (x) (format port "~x " (bits (exact->inexact x)))) row) (newline port))
                  rows)))
    ;; the compiler and the program run without the sanitizer runtime an ASan build preloads
    (let ((status (system* "env" "-u" "LD_PRELOAD" cc "-std=c99" "-O2" "-ffp-contract=off" "-Wall" "-Wextra" "-pedantic" "-Werror"
                           "-o" exe c-file driver-file "-lm")))
      (test-equal (string-append name ": compiles without a warning") 0 (status:exit-val status)))
    (let ((status (system (format #f "env -u LD_PRELOAD ~a ~a ~a ~a < ~a > ~a" exe (length rows) width
                                  (length (controller-dofs controller)) in-file out-file))))
      (test-equal (string-append name ": runs") 0 (status:exit-val status)))
    (map (lambda (line) (map (lambda (h) (string->number h 16)) (string-split line #\space)))
         (filter (lambda (l) (not (string-null? l)))
                 (string-split (call-with-input-file out-file get-string-all) #\newline)))))

(define (procedure-bits controller rows)
  (let ((f (controller->procedure controller)))
    (map (lambda (row) (map bits (f row))) rows)))

(define (check-equal name controller rows)
  (let ((expected (reference-bits controller rows))
        (compiled (compiled-bits controller rows name)))   ; its own tests run first, not nested
    (test-equal (string-append name ": C equals genome-eval bit for bit") expected compiled)
    (test-equal (string-append name ": the procedure equals genome-eval bit for bit") expected
      (procedure-bits controller rows))
    expected))

(test-group "edge cases"
  (let* ((c (expression-controller edge-genomes))
         ;; every pair of edge values in (x y), z and w random; then random rows
         (pairs (append-map (lambda (a) (map (lambda (b) (list a b (random-input) (random-input))) edge-values))
                            edge-values))
         (rows (append pairs (random-rows 200 4)))
         (expected (check-equal "edge" c rows))
         (values-of (lambda (dof) (map (lambda (row) (genome-eval (controller-genome c dof) row)) rows))))
    ;; the rows do reach the protected semantics
    (test-assert "a tiny divisor gives 1" (memv 1.0 (values-of 'd0)))
    (test-assert "a product reaches the clamp" (memv 1e12 (values-of 'd2)))
    (test-assert "a sum reaches the negative clamp" (memv -1e12 (values-of 'd3)))
    (test-assert "negative zero comes out of (neg x)" (member (bits -0.0) (map (lambda (r) (list-ref r 9)) expected)))
    (test-assert "exact inputs are taken as their doubles"
      (equal? ((controller->procedure c) (list 1/3 7 -2 10000000000000))
              (map (lambda (dof) (genome-eval (controller-genome c dof) (list 1/3 7 -2 10000000000000)))
                   (controller-dofs c))))))

(test-group "random genomes over every primitive"
  (check-equal "random" random-controller* (random-rows 300 4)))

(test-group "the gallery walker"
  (let ((n (length (operator-set-inputs (controller-operators walker)))))
    (test-equal 22 n)
    (check-equal "walker" walker (random-rows 200 n))
    (let ((text (controller->c-string walker #:name "walker")))
      (test-assert "the file names its inputs" (string-contains text "[1] \"(pos x root)\""))
      (test-assert "and its outputs" (string-contains text "[5] \"right-elbow\""))
      (test-assert "and its counts" (string-contains text "#define WALKER_INPUT_COUNT 22"))
      (test-assert "includes nothing but math.h"
        (equal? '("#include <math.h>")
                (filter (lambda (l) (string-prefix? "#include" l)) (string-split text #\newline)))))))

(test-group "genomes that read no input"
  (check-equal "constant" (make-controller `((k . ,(string->genome "(+ 2 (/ 1 0))" (operator-set '(+ /)))))
                                           #:creature 'expression)
               '(())))

;; Issue 35, item 10: gcc folds sin, cos and tanh of a constant at compile time, correctly
;; rounded, where glibc's tanh (which genome-eval calls) is 1 ulp off for some arguments: the
;; generated file passes constants through a volatile so nothing folds. Controllers whose
;; genomes read no input are all constants.
(define constant-ops (operator-set '(sin cos tanh + - * / neg abs) #:constants '(-5 5) #:inputs '()))

(test-group "transcendental operators on constants"
  (check-equal "tanh-of-constant"
               (make-controller `((k . ,(string->genome "(tanh 0.8414709848078965)" constant-ops))
                                  (s . ,(string->genome "(tanh (sin 1))" constant-ops))
                                  (c . ,(string->genome "(cos (tanh (* 3 0.7)))" constant-ops)))
                                #:creature 'expression)
               '(()))
  (for-each (lambda (k)
              (check-equal (format #f "constants-~a" k)
                           (make-controller (map (lambda (i) (cons (string->symbol (format #f "c~a" i))
                                                                   (random-genome constant-ops #:seed (+ (* 100 k) i)
                                                                                  #:method 'ramped #:limit 5
                                                                                  #:limit-type 'depth)))
                                                 (iota 60))
                                            #:creature 'expression)
                           '(())))
            (iota 8)))

;; Issue 35, items 15 and 17: #:name is a C identifier the C library and the language leave
;; free; names (DOFs, inputs, creature) reach the file only as escaped string literals, so no
;; name closes or nests a comment.
(test-group "names"
  (for-each (lambda (bad)
              (let ((c (condition-of (lambda () (controller->c-string walker #:name bad)))))
                (test-equal (string-append "#:name " bad " is refused") 'evomotion-usage-error (car c))
                (test-equal "by controller->c" "controller->c" (cadr c))))
            '("main" "int" "sin" "isfinite" "tanhf" "_walker" "__x" "malloc" "printf" "static" "bool" "FILE"))
  (test-assert "an ordinary name is taken" (string? (controller->c-string walker #:name "walker_2")))
  (let* ((names '("a*/b" "/*c" "d??/" "h*" "/i" "j*/*/k" "??="))
         (c (make-controller (map (lambda (n i) (cons (string->symbol n) (string->genome (format #f "(+ x ~a)" i) all-ops)))
                                  names (iota (length names)))
                             #:creature 'expression))
         (text (controller->c-string c)))
    (check-equal "hostile-names" c (random-rows 20 4))
    (test-assert "the names are escaped literals" (string-contains text "[0] \"a\\052\\057b\""))
    (test-assert "no name is raw in a comment" (not (string-contains text "a*/b"))))
  ;; names make-controller refuses (the name rule) are escaped all the same
  (let ((literal (@@ (evomotion codegen) c-name-literal)))
    (for-each (lambda (name)
                (let ((l (literal name)))
                  (test-assert (format #f "~s: no comment end or start, line end or trigraph" name)
                    (not (or (string-contains l "*/") (string-contains l "/*") (string-index l #\newline)
                             (string-index l #\return) (string-contains l "??"))))
                  (test-assert (format #f "~s: every backslash begins an escape" name)
                    (let loop ((i 0))
                      (let ((j (string-index l #\\ i)))
                        (or (not j)
                            (and (< (+ j 1) (string-length l))
                                 (memv (string-ref l (+ j 1)) '(#\\ #\" #\0 #\1 #\2 #\3))
                                 (loop (+ j 2)))))))))
              (list (string #\x #\* #\\ #\newline #\/ #\space #\i #\n #\t) "e\\" "f\"g"
                    (string #\tab #\x1b #\x7f) "\u00e9*/"))
    (test-equal "a splice attempt as its escapes" "\"x\\052\\\\\\012\\057\""
      (literal (string #\x #\* #\\ #\newline #\/)))))

(test-group "errors"
  (test-equal 'wrong-type-arg (car (condition-of (lambda () (controller->c 42 "x.c")))))
  (test-equal 'wrong-type-arg (car (condition-of (lambda () (controller->c walker 42)))))
  (test-equal 'evomotion-usage-error
    (car (condition-of (lambda () (controller->c walker (temp-file "bad.c") #:name "2bad")))))
  (test-equal 'wrong-type-arg (car (condition-of (lambda () (controller->procedure "walker")))))
  (let ((f (controller->procedure walker)))
    (let ((c (condition-of (lambda () (f '(1 2 3))))))
      (test-equal 'evomotion-usage-error (car c))
      (test-equal "controller->procedure" (cadr c)))
    (test-equal 'evomotion-usage-error (car (condition-of (lambda () (f (make-list 22 'a))))))))

(test-exit "codegen")
