;;; (evomotion metadata): controller metadata as the primitives hold it, (KEY . TEXT) pairs,
;;; and a controller with metadata attached directly (no .gp text in between). Internal: the
;;; public procedures are those of (evomotion controllers).
(define-module (evomotion metadata)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (srfi srfi-9)
  #:export (meta-text
            meta-text?
            meta-text-text
            meta->texts
            text->meta-value
            merge-meta
            controller-with-meta))

(define-record-type <meta-text>
  ;; A metadata value given as its .gp text, written as it is: a creature form, whose numbers
  ;; only the C++ printer and reader carry bit for bit (Guile reads -0 as exact 0).
  (meta-text text)
  meta-text?
  (text meta-text-text))

(define (meta-datum->text subr datum)
  "The canonical .gp text of one metadata datum (a number, symbol, boolean, string, or a list
or vector of them): print_datum of the datum the one converter makes of it."
  (catch 'evomotion-usage-error
    (lambda () (%datum->text datum))
    (lambda condition (raise-usage-error subr "~a" (evomotion-error-message condition)))))

(define (meta->texts subr alist)
  "ALIST as the ((KEY-STRING . VALUE-TEXT) ...) pairs the primitives take."
  (unless (and (list? alist) (and-map pair? alist))
    (raise-usage-error subr "#:meta must be an alist ((KEY . VALUE) ...), not ~s" alist))
  (map (lambda (entry)
         (let ((key (car entry)) (value (cdr entry)))
           (unless (symbol? key) (raise-usage-error subr "metadata keys must be symbols, not ~s" key))
           (cons (symbol->string key)
                 (cond
                  ((meta-text? value) (meta-text-text value))
                  ((list? value)
                   (string-join (map (lambda (d) (meta-datum->text subr d)) value) " "))
                  (else (meta-datum->text subr value))))))
       alist))

(define (text->meta-value text)
  "The metadata value whose .gp text is TEXT: the datum itself when it is a single
non-list datum, else the list of data."
  (let ((data (call-with-input-string text
                (lambda (port)
                  (let loop ((acc '()))
                    (let ((d (read port)))
                      (if (eof-object? d) (reverse acc) (loop (cons d acc)))))))))
    (if (and (= (length data) 1) (not (list? (car data)))) (car data) data)))

(define (merge-meta old new)
  "OLD (key . text) pairs with NEW's entries replacing those with the same key, new keys last."
  (append (map (lambda (entry) (or (assoc (car entry) new) entry)) old)
          (filter (lambda (entry) (not (assoc (car entry) old))) new)))

(define (controller-with-meta subr controller meta)
  "CONTROLLER with META, an alist ((KEY . VALUE) ...), merged into its own metadata as
write-controller's #:meta is (SUBR names the caller in errors): the controller that writing
it with META and reading it back gives, with the same operator set."
  (%controller-with-meta controller (merge-meta (%controller-meta controller) (meta->texts subr meta))))
