<?xml version="1.0" encoding="UTF-8"?>
<CONTROLLER-FILE>
        <CONTROLLER>
                <Size>6</Size>
                <GENOME>
                         <NODE>
                                 <Type>BINARY</Type>
                                 <Parent>NULL</Parent>
                                 <Function>*</Function>
                                 <LeftChild>
                                         <NODE>
                                                  <Type>UNARY</Type>
                                                  <Parent>BINARY</Parent>
                                                  <Function>ABS</Function>
                                                  <Child>
                                                          <NODE>
                                                                  <Type>VARIABLE</Type>
                                                                  <Parent>UNARY</Parent>
                                                                  <Function>POSITION</Function>
                                                                  <Axis>1</Axis>
                                                                  <Joint>0</Joint>
                  